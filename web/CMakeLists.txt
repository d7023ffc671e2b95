# The utterance viewer's script: src/viewer.js with three.js (npm, web/node_modules, installed by
# scripts/bootstrap) bundled by esbuild into one classic script, so that a page opened from
# file:// can run it (browsers load no ES modules there).
set(SWH_VIEWER_JS ${CMAKE_BINARY_DIR}/web/viewer.js CACHE INTERNAL "the bundled viewer")
set(esbuild ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${esbuild})
  message(WARNING "web/node_modules is missing (scripts/bootstrap installs it): the viewer is not "
                  "bundled, and its browser test will fail")
  return()
endif()
add_custom_command(
  OUTPUT ${SWH_VIEWER_JS}
  COMMAND ${esbuild} ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js --bundle --format=iife --minify
          --target=es2020 --log-level=warning --outfile=${SWH_VIEWER_JS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/src/skeleton_view.js
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Bundling the utterance viewer (three.js) with esbuild")
add_custom_target(swh_viewer ALL DEPENDS ${SWH_VIEWER_JS})

# The studio's pages (`swh studio`): each page's script bundled the same way, beside its HTML.
set(SWH_STUDIO_PAGES ${CMAKE_BINARY_DIR}/web/studio CACHE INTERNAL "the studio's pages")
set(studio ${CMAKE_CURRENT_SOURCE_DIR}/src/studio)
add_custom_command(
  OUTPUT ${SWH_STUDIO_PAGES}/review.js ${SWH_STUDIO_PAGES}/review.html
         ${SWH_STUDIO_PAGES}/operator.js ${SWH_STUDIO_PAGES}/operator.html
  COMMAND ${esbuild} ${studio}/review.js --bundle --format=iife --minify --target=es2020
          --log-level=warning --outfile=${SWH_STUDIO_PAGES}/review.js
  COMMAND ${esbuild} ${studio}/operator.js --bundle --format=iife --minify --target=es2020
          --log-level=warning --outfile=${SWH_STUDIO_PAGES}/operator.js
  COMMAND ${CMAKE_COMMAND} -E copy ${studio}/review.html ${studio}/operator.html
          ${SWH_STUDIO_PAGES}/
  DEPENDS ${studio}/api.js ${studio}/review.js ${studio}/decisions.js ${studio}/media_panel.js
          ${studio}/spectrogram.js ${CMAKE_CURRENT_SOURCE_DIR}/src/skeleton_view.js
          ${studio}/review.html ${studio}/operator.js ${studio}/operator.html
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Bundling the studio's pages with esbuild")
add_custom_target(swh_studio_pages ALL DEPENDS ${SWH_STUDIO_PAGES}/review.js
                  ${SWH_STUDIO_PAGES}/operator.js)
