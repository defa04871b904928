uav_add_gtest(NAME base_fixed_vector_test SOURCES fixed_vector_test.cpp LIBS uav_base uav_alloc_probe LABELS unit)
