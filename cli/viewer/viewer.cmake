# The grasp viewer page (issue 8): cli/viewer/build.mjs bundles src/viewer.js with three.js and
# OrbitControls (npm packages in cli/viewer/node_modules, installed by scripts/setup with
# `npm ci`) into one IIFE with esbuild and writes viewer_assets.cc, which embeds the page template
# and the bundle; the page writer (cli/viewer_page.cc) goes into trigrasp_json with it.
# Included from cli/CMakeLists.txt after trigrasp_json exists.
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
  message(WARNING "trigrasp viewer: node or cli/viewer/node_modules missing (run scripts/setup); "
                  "`trigrasp view` and `plan --html` will report that the page was not built")
  file(WRITE ${TRIGRASP_VIEWER_ASSETS}.in
       "#include <string>\nnamespace trigrasp::cli::internal {\n"
       "std::string ViewerPageTemplate() { return {}; }\n"
       "std::string ViewerScript() { return {}; }\n"
       "std::string ViewerThreeVersion() { return {}; }\n}\n")
  configure_file(${TRIGRASP_VIEWER_ASSETS}.in ${TRIGRASP_VIEWER_ASSETS} COPYONLY)
  set(TRIGRASP_VIEWER_BUNDLED OFF)
endif()

# The page writer needs the object, hand and quality libraries.
if(TARGET trigrasp_meshes AND TARGET trigrasp_kinematics AND TARGET trigrasp_quality)
  target_sources(trigrasp_json PRIVATE ${TRIGRASP_VIEWER_DIR}/../viewer_page.cc
                                       ${TRIGRASP_VIEWER_ASSETS})
  set(TRIGRASP_VIEWER_AVAILABLE ON CACHE INTERNAL "viewer page writer in trigrasp_json")
else()
  set(TRIGRASP_VIEWER_AVAILABLE OFF CACHE INTERNAL "viewer page writer in trigrasp_json")
endif()
