# unveil-replay's command line: bad values and bad files give one stderr line;
# the shipped samples replay and the summary names the CSV.
include(${CMAKE_CURRENT_LIST_DIR}/cli_expect.cmake)

set(common --roi-radius 0.5 --out ${OUT}/t.csv)
file(MAKE_DIRECTORY ${OUT})
expect_error(${REPLAY} "--roi must be X,Y,Z in metres, got '1,2'" --input ${SAMPLES}/pcd --roi 1,2 ${common})
expect_error(${REPLAY} "--roi-radius must be > 0, got -1" --input ${SAMPLES}/pcd --roi 0,0,0.4 --roi-radius -1 --out ${OUT}/t.csv)
expect_error(${REPLAY} "--stride must be >= 1, got 0" --input ${SAMPLES}/frames --roi 0,0,0.4 --stride 0 ${common})
expect_error(${REPLAY} "--safety on needs an LCM log \\(.lcm\\)" --input ${SAMPLES}/pcd --roi 0,0,0.4 --safety on ${common})
expect_error(${REPLAY} "--safety must be on or off, got 'yes'" --input ${SAMPLES}/pcd --roi 0,0,0.4 --safety yes ${common})
# An LCM log has the filter on by default (unveil-servo's default): an ROI
# file, with no arm in it, is refused unless --safety off says so.
file(WRITE ${OUT}/roi_only.yaml "roi: {center: [0.6, -0.05, 0.3], radius: 0.5}\n")
expect_error(${REPLAY} "roi_only.yaml: no robot map: the safety filter needs the arm's base and its camera's mount .*, or --safety off"
             --input ${OUT}/none.lcm --scene ${OUT}/roi_only.yaml --out ${OUT}/t.csv)
expect_error(${REPLAY} "none.lcm" --input ${OUT}/none.lcm --scene ${OUT}/roi_only.yaml --safety off --out ${OUT}/t.csv)
expect_error(${REPLAY} "nowhere: no such file or folder" --input ${OUT}/nowhere --roi 0,0,0.4 ${common})
file(WRITE ${OUT}/junk/x.pcd "not a cloud")
# A PNG cut short: libpng's own complaint must not add a line.
file(MAKE_DIRECTORY ${OUT}/cutpng)
configure_file(${SAMPLES}/frames/vine_000_intrinsics.yaml ${OUT}/cutpng/f_intrinsics.yaml COPYONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy ${SAMPLES}/frames/vine_000_depth.png ${OUT}/cutpng/f_depth.png)
execute_process(COMMAND head -c 1000 ${SAMPLES}/frames/vine_000_color.png OUTPUT_FILE ${OUT}/cutpng/f_color.png)
expect_error(${REPLAY} "f_color.png: not a readable image \\(truncated or corrupt\\)" --input ${OUT}/cutpng --roi 0,0,0.4 ${common})
expect_error(${REPLAY} "--write-clouds: '.*t.csv' exists and is not a folder" --input ${SAMPLES}/pcd --roi 0,0,0.4 --write-clouds ${OUT}/t.csv ${common})
expect_error(${REPLAY} "x.pcd: not a PCD file" --input ${OUT}/junk --roi 0,0,0.4 ${common})

execute_process(COMMAND ${REPLAY} --input ${SAMPLES}/frames --roi 0,0.01,0.45 ${common}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "3 frames replayed, 0 skipped")
  message(FATAL_ERROR "sample replay: rc=${rc} out=${out} err=${err}")
endif()
file(STRINGS ${OUT}/t.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "t.csv has ${n} lines, expected header + 3")
endif()
# --realtime gives the same CSV as the replay as fast as possible (its pacing
# is checked on LCM logs by LcmLoop.RealtimeReplayFollowsTheRecordedClock...).
execute_process(COMMAND ${REPLAY} --input ${SAMPLES}/frames --roi 0,0.01,0.45 --realtime --frame-rate 5
                --roi-radius 0.5 --out ${OUT}/t_realtime.csv RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${OUT}/t_realtime.csv realtime_csv)
execute_process(COMMAND ${REPLAY} --input ${SAMPLES}/frames --roi 0,0.01,0.45 --frame-rate 5
                --roi-radius 0.5 --out ${OUT}/t_fast5.csv RESULT_VARIABLE rc_fast)
file(READ ${OUT}/t_fast5.csv fast5_csv)
if(NOT rc EQUAL 0 OR NOT rc_fast EQUAL 0 OR NOT realtime_csv STREQUAL fast5_csv)
  message(FATAL_ERROR "--realtime: rc=${rc} out=${out} err=${err}, or its CSV differs")
endif()
file(COPY ${SAMPLES}/pcd/vine_000.pcd DESTINATION ${OUT}/mixed)
file(WRITE ${OUT}/mixed/vine_001.pcd "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0 0 1 0\n")
execute_process(COMMAND ${REPLAY} --input ${OUT}/mixed --roi 0,0.01,0.45 --skip-bad ${common}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "1 frames replayed, 1 skipped" OR NOT err MATCHES "missing field 'label'")
  message(FATAL_ERROR "--skip-bad: rc=${rc} out=${out} err=${err}")
endif()
