# The layering rule of docs/ARCHITECTURE.md, checked at configure time:
# no flight target reaches host-only code. A flight target is every target
# built with uav_flight_target() (detmath, hal core and linux, perf_model,
# engine_monitor, planner, glide, firmware_core, the MCU workloads, harnesses
# and images) plus what
# the caller names (the Linux flight process uav-planner and its init-time
# libraries). Host-only code is every target whose SOURCE_DIR lies under one
# of the FORBIDDEN directories (tools/, sim_bus/), except the ALLOWED ones
# (the configuration loader and the command-line parser of tools/, which
# depend on flight code only; their own links are walked and checked too).
#
# uav_check_flight_layering(FLIGHT t... FORBIDDEN dir... [ALLOWED t...]
#                           [RULE text] [WHAT text])
#   Walks LINK_LIBRARIES and INTERFACE_LINK_LIBRARIES of every flight target
#   recursively and stops the configuration with FATAL_ERROR, naming the
#   flight target, the offending target and the link chain between them.
#   RULE and WHAT word the message for a rule other than flight -> host (the
#   top level also keeps the performance model off hal and everything above
#   it: FLIGHT perf_model, FORBIDDEN the other components' folders).
#   Imported targets (Eigen, toml++, GTest) are external and not walked.
#   Cost: one visit per target reached; a few milliseconds for this project.
#
# Its negative test (tests/layering/, ctest cmake_layering_check, label
# unit) configures a small project with a wrong link and expects this
# message.

# Global list of flight targets, filled by uav_flight_target() (UavCommon.cmake).
define_property(GLOBAL PROPERTY UAV_FLIGHT_TARGETS
  BRIEF_DOCS "Targets built as flight code"
  FULL_DOCS "Every target passed to uav_flight_target(); checked by uav_check_flight_layering().")

function(uav_mark_flight_target target)
  set_property(GLOBAL APPEND PROPERTY UAV_FLIGHT_TARGETS ${target})
endfunction()

# A link item as written in LINK_LIBRARIES -> the target it names, or "" when
# it names no target of this project (a path, a -l flag, a directory marker).
function(_uav_layering_item_target item out)
  set(name "${item}")
  # $<LINK_ONLY:x> is how CMake records PRIVATE links of static libraries.
  if(name MATCHES "^\\$<LINK_ONLY:(.+)>$")
    set(name "${CMAKE_MATCH_1}")
  endif()
  # Other generator expressions and the ::@(dir) markers CMake puts around
  # links made from another directory.
  if(name MATCHES "^\\$<" OR name MATCHES "^::@")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  if(NOT TARGET "${name}")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  get_target_property(aliased "${name}" ALIASED_TARGET)
  if(aliased)
    set(name "${aliased}")
  endif()
  set(${out} "${name}" PARENT_SCOPE)
endfunction()

function(uav_check_flight_layering)
  cmake_parse_arguments(A "" "RULE;WHAT" "FLIGHT;FORBIDDEN;ALLOWED" ${ARGN})
  if(NOT A_RULE)
    set(A_RULE "flight code must not link tools/ or sim_bus/ (only ${A_ALLOWED}; docs/ARCHITECTURE.md)")
  endif()
  if(NOT A_WHAT)
    set(A_WHAT "host-only code")
  endif()
  set(errors "")
  foreach(root IN LISTS A_FLIGHT)
    if(NOT TARGET "${root}")
      continue()
    endif()
    # Breadth-first walk; `chain_<t>` remembers how t was reached.
    set(queue "${root}")
    set(seen "${root}")
    set(chain_${root} "${root}")
    while(queue)
      list(POP_FRONT queue t)
      get_target_property(imported "${t}" IMPORTED)
      if(imported)
        continue()
      endif()
      set(links "")
      get_target_property(type "${t}" TYPE)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        get_target_property(l "${t}" LINK_LIBRARIES)
        if(l)
          list(APPEND links ${l})
        endif()
      endif()
      get_target_property(il "${t}" INTERFACE_LINK_LIBRARIES)
      if(il)
        list(APPEND links ${il})
      endif()
      foreach(item IN LISTS links)
        _uav_layering_item_target("${item}" dep)
        if(NOT dep OR dep IN_LIST seen)
          continue()
        endif()
        list(APPEND seen "${dep}")
        set(chain_${dep} "${chain_${t}} -> ${dep}")
        get_target_property(dep_imported "${dep}" IMPORTED)
        if(NOT dep_imported AND NOT dep IN_LIST A_ALLOWED)
          get_target_property(dir "${dep}" SOURCE_DIR)
          foreach(forbidden IN LISTS A_FORBIDDEN)
            cmake_path(IS_PREFIX forbidden "${dir}" NORMALIZE under)
            if(under)
              string(APPEND errors
                "\n  flight target '${root}' reaches '${dep}' (${dir}), ${A_WHAT} under ${forbidden}:"
                "\n    ${chain_${dep}}")
              break()
            endif()
          endforeach()
        endif()
        list(APPEND queue "${dep}")
      endforeach()
    endwhile()
  endforeach()
  if(errors)
    message(FATAL_ERROR "Layering violation: ${A_RULE}:${errors}")
  endif()
endfunction()
