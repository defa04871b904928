# Negative test of the configure-time layering check (cmake/UavLayering.cmake):
# configures tests/layering/project once per case and expects the check to
# pass on the good layout and to fail, naming the offending link, on each
# wrong one. Run: cmake -DUAV_REPO_DIR=<repo> -DWORK_DIR=<scratch> -P run_layering_test.cmake
if(NOT UAV_REPO_DIR OR NOT WORK_DIR)
  message(FATAL_ERROR "usage: cmake -DUAV_REPO_DIR=... -DWORK_DIR=... -P run_layering_test.cmake")
endif()
set(failures "")
function(run_case name expect_ok expect_text)
  set(bin ${WORK_DIR}/${name})
  file(REMOVE_RECURSE ${bin})
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${UAV_REPO_DIR}/tests/layering/project -B ${bin}
            -DUAV_REPO_DIR=${UAV_REPO_DIR} -DUAV_LAYERING_CASE=${name}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(all "${out}${err}")
  string(REGEX REPLACE "[ \n]+" " " flat "${all}")
  if(expect_ok)
    if(NOT rc EQUAL 0)
      set(failures "${failures}\ncase ${name}: expected the check to pass, exit ${rc}:\n${all}" PARENT_SCOPE)
    endif()
  else()
    if(rc EQUAL 0)
      set(failures "${failures}\ncase ${name}: expected a layering violation, configuration passed" PARENT_SCOPE)
    elseif(NOT flat MATCHES "Layering violation")
      set(failures "${failures}\ncase ${name}: failed without the layering message:\n${all}" PARENT_SCOPE)
    else()
      string(FIND "${flat}" "${expect_text}" at)
      if(at EQUAL -1)
        set(failures "${failures}\ncase ${name}: message lacks '${expect_text}':\n${all}" PARENT_SCOPE)
      endif()
    endif()
  endif()
  message(STATUS "case ${name}: exit ${rc}")
endfunction()

run_case(good TRUE "")
run_case(tools FALSE "flight target 'flight_core' reaches 'tools_render'")
run_case(sim FALSE "flight_process -> sim_truth")
run_case(via_allowed FALSE "flight_process -> flight_setup -> tools_config -> sim_truth")
if(failures)
  message(FATAL_ERROR "layering check test failed:${failures}")
endif()
message(STATUS "layering check: good layout passes, 3 wrong links rejected")
