// The lane form of the pair physics for eight lanes (lubcontact_lanes_avx512.h).
// Built with AVX-512 flags into an executable of its own, and only where the
// build machine can run it (tests/CMakeLists.txt).

#define LUBCONTACT_ISA avx512
#include "lubcontact_kernels.h"
#include "lubcontact_lanes_avx512.h"

#include "lanes_checks.h"

TEST(Lanes8, LogPositiveAgreesWithTheOnePairLogarithm) { check_log_positive<Lanes8>(); }
TEST(Lanes8, RowsAndLanesAreTransposes) { check_transposes<Lanes8>(); }
TEST(Lanes8, EachLaneEqualsTheOnePairKernels) { check_lane_pair_forces<Lanes8>(); }
