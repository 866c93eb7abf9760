# The stability suite: every pitfall that applies to the CPU path, each measured with its fix on
# (must hold) and off (must fail).  ctest -L stability.
vr_add_gtest(test_stability LABEL stability
  SOURCES test_stability.cpp cases_geometry.cpp cases_sampling.cpp cases_compositing.cpp)
