# The benchmark harness's plumbing (bench/compare_vtk.py; docs/benchmarks.md), never its speed:
# speed targets live in the benchmark's printed numbers, not in timed tests.  `--quick --no-vtk`
# runs every built chapter row once (1 frame, 32 x 32) with the options the benchmark gives it,
# so the test fails when the script breaks, when a chapter rejects its row's options, or when
# chapter 01 (always built) is not measured.  ctest -L bench-smoke
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(bench_out ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME bench.smoke
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/compare_vtk.py --quick --no-vtk
      --rows all --require ch01-plumbing --build-dir ${CMAKE_BINARY_DIR} --volume ${CRANIUM_PATH}
      --results ${bench_out}/results --work ${bench_out}/work)
  # The set-up check: a missing VTK peer script is a one-line error naming the path, not a trace.
  add_test(NAME bench.smoke_missing_vtk_peer
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/compare_vtk.py --quick
      --rows ch01-plumbing --build-dir ${CMAKE_BINARY_DIR} --volume ${CRANIUM_PATH}
      --vtk-peer ${bench_out}/no_such_dir/render.py
      --results ${bench_out}/results_missing --work ${bench_out}/work_missing)
  set_tests_properties(bench.smoke_missing_vtk_peer PROPERTIES
    PASS_REGULAR_EXPRESSION "compare_vtk: error: VTK's timing script is missing: [^\n]*no_such_dir")
  # A row added with --row runs beside the ones --rows names (it was once silently dropped).
  add_test(NAME bench.smoke_extra_row
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/compare_vtk.py --quick --no-vtk
      --rows ch01-plumbing --row "ch06-extra 06_* none none none --ert 0.01"
      --require ch01-plumbing,ch06-extra --build-dir ${CMAKE_BINARY_DIR} --volume ${CRANIUM_PATH}
      --results ${bench_out}/results_extra --work ${bench_out}/work_extra)
  # A run that measures nothing (a wrong --build-dir) exits 2 and keeps the last results: it once
  # replaced them with a table of "not built" and exited 0.
  add_test(NAME bench.smoke_nothing_measured
    COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && echo kept > \"$1/vtk_compare.md\" && \"$2\" \"$3\" --quick --no-vtk --rows ch01-plumbing --build-dir \"$1/no_build\" --volume \"$4\" --results \"$1\" --work \"$1/work\"; rc=$?; echo \"exit $rc\"; [ $rc -eq 2 ] && [ \"$(cat \"$1/vtk_compare.md\")\" = kept ] && [ ! -e \"$1/vtk_compare.jsonl\" ]"
      sh ${bench_out}/results_nothing ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/compare_vtk.py ${CRANIUM_PATH})
  # bench/ab.py: variants side by side, and a variant that changes the picture is reported (exit 2).
  add_test(NAME bench.ab_smoke
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab.py --chapter 06_* --volume shepp-logan:48
      --width 40 --height 32 --rounds 1 --frames 1 --variant "tiles 8=--tile-pixels 8" --variant "rows=--tiles off"
      --build-dir ${CMAKE_BINARY_DIR} --results ${bench_out}/results_ab --work ${bench_out}/work_ab)
  set_tests_properties(bench.ab_smoke PROPERTIES PASS_REGULAR_EXPRESSION "\\| rows \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| yes \\|")
  add_test(NAME bench.ab_reports_a_changed_image
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab.py --chapter 06_* --volume shepp-logan:48
      --width 40 --height 32 --rounds 1 --frames 1 --variant "plain=" --variant "coarse ert=--ert 0.5"
      --build-dir ${CMAKE_BINARY_DIR} --results ${bench_out}/results_ab2 --work ${bench_out}/work_ab2)
  set_tests_properties(bench.ab_reports_a_changed_image PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| coarse ert \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| NO \\|")
  # Two builds side by side (--variant-build): here the same build twice, so the same image; a
  # variant whose build folder holds no chapter is a one-line error, not a run of the other build.
  add_test(NAME bench.ab_two_builds
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab.py --chapter 06_* --volume shepp-logan:48
      --width 40 --height 32 --rounds 1 --frames 1 --variant "this=" --variant "again=" --variant-build "again=${CMAKE_BINARY_DIR}"
      --build-dir ${CMAKE_BINARY_DIR} --results ${bench_out}/results_ab3 --work ${bench_out}/work_ab3)
  set_tests_properties(bench.ab_two_builds PROPERTIES
    PASS_REGULAR_EXPRESSION "Variant `again` runs .*\\| again \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\| yes \\|")
  add_test(NAME bench.ab_variant_build_missing
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/ab.py --chapter 06_* --volume shepp-logan:48
      --rounds 1 --frames 1 --variant "this=" --variant "other=" --variant-build "other=${bench_out}/no_such_build"
      --build-dir ${CMAKE_BINARY_DIR} --results ${bench_out}/results_ab4 --work ${bench_out}/work_ab4)
  set_tests_properties(bench.ab_variant_build_missing PROPERTIES
    PASS_REGULAR_EXPRESSION "--variant-build other: no chapter 06_\\* under .*no_such_build: build it first")
  # The model of VTK's display step that the accuracy table's like-for-like columns use
  # (docs/06): by hand, and against a picture VTK made (data/, see the script's header).
  add_test(NAME bench.vtk_display_model
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_display.py)
  set_tests_properties(bench.vtk_display_model PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed")
  # bench/plot_vtk_compare.py: one bar per row, step and view, from the latest of the runs given
  # (it once drew every run's bar side by side).
  add_test(NAME bench.plot_latest_run
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_latest.py)
  set_tests_properties(bench.plot_latest_run PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed")
  # bench/vtk_raw_image.py without the peer's path: a one-line error, not a trace.
  add_test(NAME bench.vtk_raw_image_needs_peer
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/vtk_raw_image.py --raw-out ${bench_out}/raw.png)
  set_tests_properties(bench.vtk_raw_image_needs_peer PROPERTIES
    PASS_REGULAR_EXPRESSION "vtk_raw_image: give --peer PATH and --raw-out PATH")
  # bench/vtk_rounds.py: round by round from a committed run (its view 2 at 1 mm: the 0.42 of its
  # .md, and 20 / 47 ms, its fastest rounds); a file that is not a compare_vtk.py .jsonl: one line.
  add_test(NAME bench.vtk_rounds
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/vtk_rounds.py
      ${CMAKE_SOURCE_DIR}/bench/results/vtk_compare_ch06_lanes_show_1mm_c.jsonl)
  set_tests_properties(bench.vtk_rounds PROPERTIES PASS_REGULAR_EXPRESSION
    "\\| ch06-composite \\| 1 \\| 2 \\| 21 24 22 21 20 21 23 \\| 50 75 49 50 50 55 47 \\| 0\\.42 \\| 0\\.43 \\|")
  add_test(NAME bench.vtk_rounds_bad_file
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/vtk_rounds.py
      ${CMAKE_SOURCE_DIR}/bench/results/vtk_compare_ch06_lanes_show_1mm_c.md)
  set_tests_properties(bench.vtk_rounds_bad_file PROPERTIES PASS_REGULAR_EXPRESSION
    "vtk_rounds: [^\n]*vtk_compare_ch06_lanes_show_1mm_c\\.md line 1: not a compare_vtk\\.py result line")
  # bench/sweep.py's quickest part, with VTK's script missing: it says once why VTK's points are
  # left out and still measures its own rows (it must not stop, nor leave them out silently).
  add_test(NAME bench.sweep_without_vtk
    COMMAND sh -c "\"$1\" \"$2\" --quick --only scaling --build-dir \"$3\" --vtk-peer \"$4/no_such_dir/render.py\" --results \"$4\" --work \"$4/work\" --csv scaling.csv && grep -c '^scaling,image side,06_making_it_fast,' \"$4/scaling.csv\""
      sh ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/sweep.py ${CMAKE_BINARY_DIR} ${bench_out}/results_sweep)
  set_tests_properties(bench.sweep_without_vtk PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION
    "sweep: no VTK points: VTK's timing script is missing: [^\n]*no_such_dir.*\n3\n")
  set_tests_properties(bench.smoke bench.smoke_missing_vtk_peer bench.sweep_without_vtk bench.smoke_extra_row bench.smoke_nothing_measured bench.ab_smoke
    bench.ab_reports_a_changed_image bench.ab_two_builds bench.ab_variant_build_missing bench.vtk_display_model
    bench.vtk_raw_image_needs_peer bench.vtk_rounds bench.vtk_rounds_bad_file bench.plot_latest_run
    PROPERTIES LABELS bench-smoke)
endif()
