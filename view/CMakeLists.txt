# tthex view (docs/view.md): the server over cpp-httplib (Debian
# libcpp-httplib-dev, built with TLS/zlib/brotli, so its pkg-config flags
# must be used for the same class layouts) and the page, bundled with
# esbuild from view/web (npm ci from the committed package-lock.json).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB IMPORTED_TARGET cpp-httplib)
endif()
find_package(nlohmann_json 3 QUIET)
if(NOT HTTPLIB_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "tthex view: no (install libcpp-httplib-dev nlohmann-json3-dev)")
  return()
endif()

file(GLOB view_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tthex_view STATIC ${view_srcs})
target_include_directories(tthex_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tthex_view PUBLIC tthex::hexmesh nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB tthex_warnings)
set(TTHEX_VIEW_WEB_OUT ${CMAKE_CURRENT_BINARY_DIR}/web CACHE INTERNAL "")
target_compile_definitions(tthex_view PRIVATE TTHEX_VIEW_WEB_BUILD_DIR="${TTHEX_VIEW_WEB_OUT}")
install(DIRECTORY ${TTHEX_VIEW_WEB_OUT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tthex/view
  OPTIONAL FILES_MATCHING PATTERN "*.html" PATTERN "*.js" PATTERN "*.css")

# The page: view_web runs build.mjs (npm ci when node_modules is missing or
# older than package-lock.json, then esbuild; offline once installed).
find_program(TTHEX_NODE node)
if(NOT TTHEX_NODE)
  message(STATUS "tthex view page: no (install nodejs and npm; tthex view will say so)")
  return()
endif()
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
file(GLOB web_inputs CONFIGURE_DEPENDS ${web_src}/src/*)
set(web_outputs ${TTHEX_VIEW_WEB_OUT}/index.html ${TTHEX_VIEW_WEB_OUT}/app.js
  ${TTHEX_VIEW_WEB_OUT}/app.css)
add_custom_command(OUTPUT ${web_outputs}
  COMMAND ${TTHEX_NODE} ${web_src}/build.mjs ${TTHEX_VIEW_WEB_OUT}
  DEPENDS ${web_inputs} ${web_src}/build.mjs ${web_src}/package-lock.json
  WORKING_DIRECTORY ${web_src}
  COMMENT "Bundling the tthex view page (esbuild)")
add_custom_target(view_web ALL DEPENDS ${web_outputs})
