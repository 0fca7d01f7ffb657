# Browser tests: Debian's Chromium, headless, driven by npm playwright-core (tests/web/package.json), against a
# `fayin serve` each test file starts on 127.0.0.1 (harness.mjs). deploy/install.sh installs chromium and runs
# npm ci; without them a test prints SKIP and exits 77. Each browser test runs alone (RUN_SERIAL): it renders
# WebGL in software on the same two cores, and the room test's three screens, starved by a test running beside
# it, once drew 2 frames a second and timed out.
find_program(FAYIN_NODE node)
if(NOT FAYIN_NODE)
  message(WARNING "node not found: the browser tests are not registered (deploy/install.sh installs Node.js)")
  return()
endif()

foreach(name player pair layout child accounts records attempts hanzi room perception pages)
  add_test(NAME browser_${name} COMMAND "${FAYIN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.mjs")
  set_tests_properties(browser_${name} PROPERTIES
    ENVIRONMENT "FAYIN_BINARY=$<TARGET_FILE:fayin>;FAYIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};FAYIN_ARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}"
    SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE
    TIMEOUT 300)
endforeach()

# The web client's source read by node alone, no browser and no server (string tables, the shared head, the mesh
# section, the frame decoder, which needs web/node_modules or skips): quick, so neither serial nor given the
# server's environment.
foreach(name strings page_head articulator mesh_section frame_decoder recorder typed_hanzi stream)
  add_test(NAME browser_${name} COMMAND "${FAYIN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.test.mjs")
  set_tests_properties(browser_${name} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endforeach()

# How fayin reads 3,000 common words against npm pinyin-pro (docs/readings.md): node and the fayin binary, no
# browser; skips without python3-jieba's word list or tests/web/node_modules.
add_test(NAME readings_agreement COMMAND "${FAYIN_NODE}" "${PROJECT_SOURCE_DIR}/tests/text/readings.test.mjs")
set_tests_properties(readings_agreement PROPERTIES
  ENVIRONMENT "FAYIN_BINARY=$<TARGET_FILE:fayin>;FAYIN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77
  TIMEOUT 120)
