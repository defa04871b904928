# Every detmath function against glibc libm (an independent implementation)
# over its domain, with ulp or absolute bounds; special values and cutoffs.
uav_add_gtest(NAME detmath_test SOURCES detmath_test.cpp LIBS detmath LABELS unit)
