# The engine-out study (issue 11) in small, checked by the independent offline
# computation (offline_check.py): 6 failure instants x 2 days x 5 winds x 2
# aircraft = 120 glides (about 10 s on 2 cores). The full study (52 instants,
# 1040 glides) is the command in docs/engine-out.md.
if(TARGET uav-sim)
  add_test(NAME engine_out_study_small
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_study.sh $<TARGET_FILE:uav-sim> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/study 6)
  set_tests_properties(engine_out_study_small PROPERTIES LABELS sim TIMEOUT 120)
endif()
# The engine_out JSON object, the picture's glide layer, bad landing sites (exit 2, key named).
if(TARGET uav-sim)
  add_test(NAME engine_out_outputs
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py $<TARGET_FILE:uav-sim> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/outputs)
  set_tests_properties(engine_out_outputs PROPERTIES LABELS sim TIMEOUT 60)
endif()
