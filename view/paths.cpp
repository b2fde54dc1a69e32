// tthex view -- where a save may write: inside the folder the session was
// started in, never through ".." or a symbolic link out of it.
#include "view/session.h"

#include <algorithm>

namespace tthex::view {

namespace fs = std::filesystem;

namespace {

bool within(const fs::path& p, const fs::path& root) {
  const auto r = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
  return r.first == root.end();
}

}  // namespace

fs::path confined_path(const fs::path& root, const std::string& rel) {
  const std::string where = "save: '" + rel + "': ";
  if (rel.empty())
    throw RequestError(400, "save: give a file name such as out.vtu");
  if (rel.size() > 1024 || rel.find('\0') != std::string::npos)
    throw RequestError(400, "save: the path is too long or holds a NUL byte");
  const fs::path p(rel);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory())
    throw RequestError(
        403, where + "absolute paths are refused; name a file inside " +
                 root.string());
  for (const fs::path& part : p)
    if (part == "..")
      throw RequestError(
          403, where + "'..' is refused; saves stay inside " + root.string());
  if (!p.has_filename() || p.filename() == ".")
    throw RequestError(400, where + "names a folder, not a file");
  std::error_code ec;
  const fs::path parent = fs::canonical(root / p.parent_path(), ec);
  if (ec || !fs::is_directory(parent))
    throw RequestError(400, where + "its folder does not exist");
  if (!within(parent, root))
    throw RequestError(
        403, where + "its folder is a symbolic link out of " + root.string());
  const fs::path target = parent / p.filename();
  const fs::file_status st = fs::symlink_status(target, ec);
  if (fs::is_symlink(st))
    throw RequestError(403, where + "is a symbolic link; refused");
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw RequestError(400, where + "exists and is not a regular file");
  return target;
}

}  // namespace tthex::view
