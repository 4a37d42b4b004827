// The lane form of the pair physics for four lanes (lubcontact_lanes_avx2.h).
// Built with -mavx2 -mfma into the AVX2 test executable, and only where the
// build machine can run it (tests/CMakeLists.txt).

#define LUBCONTACT_ISA avx2
#include "lubcontact_kernels.h"
#include "lubcontact_lanes_avx2.h"

#include "lanes_checks.h"

TEST(Lanes4, LogPositiveAgreesWithTheOnePairLogarithm) { check_log_positive<Lanes4>(); }
TEST(Lanes4, RowsAndLanesAreTransposes) { check_transposes<Lanes4>(); }
TEST(Lanes4, EachLaneEqualsTheOnePairKernels) { check_lane_pair_forces<Lanes4>(); }
