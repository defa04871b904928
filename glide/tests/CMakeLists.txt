# Glide planner against closed-form footprints, independent route checks,
# named statuses, bounded work and zero heap.
uav_add_gtest(NAME glide_planner_test SOURCES glide_planner_test.cpp LIBS glide uav_alloc_probe LABELS unit)
