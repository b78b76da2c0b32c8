# The grasp viewer page: json/viewer/build.mjs bundles src/viewer.js with three.js and
# OrbitControls (npm packages in json/viewer/node_modules, installed by scripts/setup with
# `npm ci`) into one IIFE with esbuild and writes viewer_assets.cc, which embeds the page template
# and the bundle; it is compiled into trigrasp_json with the page writer (json/viewer_page.cc).
# Included from json/CMakeLists.txt after trigrasp_json exists.
set(TRIGRASP_VIEWER_DIR ${CMAKE_CURRENT_LIST_DIR})
set(TRIGRASP_VIEWER_ASSETS ${CMAKE_BINARY_DIR}/viewer/viewer_assets.cc)
find_program(TRIGRASP_NODE NAMES node nodejs)

if(TRIGRASP_NODE AND EXISTS ${TRIGRASP_VIEWER_DIR}/node_modules/esbuild/package.json
   AND EXISTS ${TRIGRASP_VIEWER_DIR}/node_modules/three/package.json)
  add_custom_command(
    OUTPUT ${TRIGRASP_VIEWER_ASSETS} ${CMAKE_BINARY_DIR}/viewer/viewer.js
    COMMAND ${TRIGRASP_NODE} ${TRIGRASP_VIEWER_DIR}/build.mjs
            --cc ${TRIGRASP_VIEWER_ASSETS} --js ${CMAKE_BINARY_DIR}/viewer/viewer.js
    DEPENDS ${TRIGRASP_VIEWER_DIR}/build.mjs ${TRIGRASP_VIEWER_DIR}/src/viewer.js
            ${TRIGRASP_VIEWER_DIR}/src/page.html ${TRIGRASP_VIEWER_DIR}/package-lock.json
            ${TRIGRASP_VIEWER_DIR}/node_modules/three/package.json
    WORKING_DIRECTORY ${TRIGRASP_VIEWER_DIR}
    COMMENT "Bundling the viewer page (three.js + OrbitControls) with esbuild"
    VERBATIM)
  set(TRIGRASP_VIEWER_BUNDLED ON)
else()
  message(WARNING "trigrasp viewer: node or json/viewer/node_modules missing (run scripts/setup); "
                  "`trigrasp view` and `plan --html` will report that the page was not built")
  file(WRITE ${TRIGRASP_VIEWER_ASSETS}.in
       "#include <string>\nnamespace trigrasp::json::internal {\n"
       "std::string ViewerPageTemplate() { return {}; }\n"
       "std::string ViewerScript() { return {}; }\n"
       "std::string ViewerThreeVersion() { return {}; }\n}\n")
  configure_file(${TRIGRASP_VIEWER_ASSETS}.in ${TRIGRASP_VIEWER_ASSETS} COPYONLY)
  set(TRIGRASP_VIEWER_BUNDLED OFF)
endif()
target_sources(trigrasp_json PRIVATE ${TRIGRASP_VIEWER_ASSETS})
# The bundle itself goes into the data folder too (the page writer has it compiled in).
if(TRIGRASP_VIEWER_BUNDLED)
  install(FILES ${CMAKE_BINARY_DIR}/viewer/viewer.js DESTINATION ${TRIGRASP_INSTALL_DATADIR}/viewer)
endif()
