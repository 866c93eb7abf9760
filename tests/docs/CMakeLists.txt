# The docs' checks (docs/index.md, "For chapter authors"): ctest -L docs; the browser alone: -L docs-browser.
#   docs.check            quotes match their source regions, the index lists every page, links resolve
#   docs.check_self_test  each of those problems is caught on a small made-up tree
#   docs.html             docs/build_html.sh builds every page into <build>/docs-html (pandoc, MathJax)
#   docs.offline          the pages load nothing from outside (no CDN), everything they load exists
#   docs.browser          headless Chromium: every formula typeset, every image loaded; screenshots
#                         of the index and chapter 01 in <build>/docs-screenshots
# The Debian packages they need (pandoc, libjs-mathjax, chromium) are in scripts/setup.sh; a missing
# one fails its test with the apt-get line to run.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(docs_html ${CMAKE_BINARY_DIR}/docs-html)

add_test(NAME docs.check COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/docs/check_docs.py)
add_test(NAME docs.check_self_test COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/docs/check_docs.py --self-test)
add_test(NAME docs.html COMMAND sh ${CMAKE_SOURCE_DIR}/docs/build_html.sh ${docs_html})
add_test(NAME docs.offline_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_offline.py --self-test)
add_test(NAME docs.offline COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_offline.py ${docs_html})
add_test(NAME docs.browser COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.py
                                   ${docs_html} ${CMAKE_BINARY_DIR}/docs-screenshots)

set_tests_properties(docs.check docs.check_self_test docs.offline_self_test PROPERTIES LABELS docs)
set_tests_properties(docs.html PROPERTIES LABELS "docs;docs-browser" FIXTURES_SETUP docs_html)
set_tests_properties(docs.offline PROPERTIES LABELS docs FIXTURES_REQUIRED docs_html)
set_tests_properties(docs.browser PROPERTIES LABELS "docs;docs-browser" FIXTURES_REQUIRED docs_html
                     TIMEOUT 300)
