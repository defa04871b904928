add_library(flight_core INTERFACE)
# The performance model's stand-in: links nothing (case model_hal adds hal_bus).
add_library(flight_model INTERFACE)
add_library(flight_core_alias ALIAS flight_core)
# Static libraries need a compiler; their PRIVATE links appear as
# $<LINK_ONLY:x> in INTERFACE_LINK_LIBRARIES, written out here instead
# (case sim), and links through an ALIAS are resolved.
add_library(flight_setup INTERFACE)
target_link_libraries(flight_setup INTERFACE tools_config flight_core_alias)
add_library(flight_process INTERFACE)
target_link_libraries(flight_process INTERFACE flight_setup)
if(UAV_LAYERING_CASE STREQUAL "sim")
  target_link_libraries(flight_process INTERFACE "$<LINK_ONLY:sim_truth>")
endif()
