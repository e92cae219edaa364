# unveil-fit-segmentation's command line on the shipped orchard pictures:
# fits each model, writes the YAML and the overlays, scores a file without
# fitting, and the fitted file is read by unveil-replay's --segmentation;
# with two fitting images, the leave-one-image-out rows (unless
# --no-cross-validate); bad input gives one stderr line naming the file.
include(${CMAKE_CURRENT_LIST_DIR}/cli_expect.cmake)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(F ${SAMPLES}/fruit/fruit_)
foreach(model hsv gmm)
  execute_process(COMMAND ${FIT} --model ${model} --image ${F}0_color.png --mask ${F}0_mask.png
                  --test-image ${F}1_color.png --test-mask ${F}1_mask.png --out ${OUT}/${model}.yaml
                  --overlays ${OUT}/overlays_${model}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "${model} fitted on 1 image")
    message(FATAL_ERROR "fit ${model}: rc=${rc} out=${out} err=${err}")
  endif()
  # The CSV: a header, the fitting image, the test image; precision >= 0.95 on the test image.
  string(REGEX MATCH "\ntest,[^\n]*fruit_1_color.png,[0-9]+,[0-9]+,[0-9]+,[0-9]+,(1|0\\.9[5-9][0-9]*),(1|0\\.[0-9]+)" row "${out}")
  if(row STREQUAL "")
    message(FATAL_ERROR "fit ${model}: no test row of precision >= 0.95 in:\n${out}")
  endif()
  foreach(f fruit_0_color_overlay.png fruit_0_color_labels.png fruit_1_color_overlay.png fruit_1_color_labels.png)
    if(NOT EXISTS ${OUT}/overlays_${model}/${f})
      message(FATAL_ERROR "fit ${model}: no ${f}")
    endif()
  endforeach()
  file(STRINGS ${OUT}/${model}.yaml model_line REGEX "^model: ")
  if(NOT model_line STREQUAL "model: ${model}")
    message(FATAL_ERROR "${model}.yaml: '${model_line}'")
  endif()
  # Scoring the written file gives the same test row.
  execute_process(COMMAND ${FIT} --segmentation ${OUT}/${model}.yaml --test-image ${F}1_color.png
                  --test-mask ${F}1_mask.png RESULT_VARIABLE rc OUTPUT_VARIABLE rescored)
  string(STRIP "${row}" row)
  string(FIND "${rescored}" "${row}" at)
  if(NOT rc EQUAL 0 OR at LESS 0)
    message(FATAL_ERROR "rescoring ${model}.yaml: rc=${rc}, '${rescored}' lacks '${row}'")
  endif()
  # The other programs read it.
  execute_process(COMMAND ${REPLAY} --input ${SAMPLES}/frames --roi 0,0.01,0.45 --roi-radius 0.5
                  --segmentation ${OUT}/${model}.yaml --out ${OUT}/replay_${model}.csv
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "3 frames replayed")
    message(FATAL_ERROR "unveil-replay --segmentation ${model}.yaml: rc=${rc} out=${out} err=${err}")
  endif()
  message(STATUS "ok: ${model}: ${row}")
  set(test_row_${model} "${row}")
endforeach()

# Fitted on both pictures: a cross-validation row per held-out picture and
# their pooled "all"; the fold that holds fruit_1 out is the fit on fruit_0
# alone, so its counts are the test row above.
foreach(model hsv gmm)
  execute_process(COMMAND ${FIT} --model ${model} --image ${F}0_color.png --mask ${F}0_mask.png
                  --image ${F}1_color.png --mask ${F}1_mask.png --out ${OUT}/${model}_both.yaml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "^test," "cross-validation," fold "${test_row_${model}}")
  string(FIND "${out}" "\n${fold}\n" at)
  if(NOT rc EQUAL 0 OR at LESS 0 OR NOT out MATCHES "\ncross-validation,[^\n]*fruit_0_color.png,"
     OR NOT out MATCHES "\ncross-validation,all,[0-9]+,[0-9]+,[0-9]+,[0-9]+,[0-9.]+,[0-9.]+\n"
     OR NOT err MATCHES "cross-validated")
    message(FATAL_ERROR "cross-validation ${model}: rc=${rc}, no '${fold}' or pooled row in:\n${out}\n${err}")
  endif()
  message(STATUS "ok: ${model}: ${fold}")
endforeach()
execute_process(COMMAND ${FIT} --model hsv --image ${F}0_color.png --mask ${F}0_mask.png --image ${F}1_color.png
                --mask ${F}1_mask.png --out ${OUT}/hsv_both.yaml --no-cross-validate
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_QUIET)
if(NOT rc EQUAL 0 OR out MATCHES "cross-validation" OR NOT out MATCHES "\nfit,all,")
  message(FATAL_ERROR "--no-cross-validate: rc=${rc}:\n${out}")
endif()

# The base's depth cleaning is kept in the fitted file.
file(WRITE ${OUT}/base.yaml "open_kernel: 1\ndepth_edge_ratio: 0.03\nspeckle_max_area: 4\n")
execute_process(COMMAND ${FIT} --model hsv --segmentation ${OUT}/base.yaml --image ${F}0_color.png --mask ${F}0_mask.png
                --out ${OUT}/with_cleaning.yaml RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
file(READ ${OUT}/with_cleaning.yaml fitted)
if(NOT rc EQUAL 0 OR NOT fitted MATCHES "open_kernel: 1\n" OR NOT fitted MATCHES "depth_edge_ratio: 0.03"
   OR NOT fitted MATCHES "speckle_max_area: 4")
  message(FATAL_ERROR "fit over a base: rc=${rc}, the base's fields are not all in:\n${fitted}")
endif()

expect_error(${FIT} "give --model to fit, or --segmentation FILE to score it" --image ${F}0_color.png --mask ${F}0_mask.png)
expect_error(${FIT} "each --image needs its --mask \\(got 1 and 0\\)" --model hsv --image ${F}0_color.png --out ${OUT}/x.yaml)
expect_error(${FIT} "--model must be hsv or gmm, got 'lut'" --model lut --image ${F}0_color.png --mask ${F}0_mask.png --out ${OUT}/x.yaml)
expect_error(${FIT} "nowhere.png: cannot read the mask \\(no such file\\)" --model hsv --image ${F}0_color.png --mask ${OUT}/nowhere.png --out ${OUT}/x.yaml)
expect_error(${FIT} "fruit_1_mask.png: the mask is 320x240 but .*vine_000_color.png is 640x360" --model hsv
             --image ${SAMPLES}/frames/vine_000_color.png --mask ${F}1_mask.png --out ${OUT}/x.yaml)
expect_error(${FIT} "--beta must be > 0, got 0" --model hsv --image ${F}0_color.png --mask ${F}0_mask.png --out ${OUT}/x.yaml --beta 0)
