// The two SIMD forms that issue 17 weighed, on the same queue of pairs:
// pair_forces<Batch> (the package's), and pair_forces<double> in a loop
// under #pragma omp simd (compiler vectorisation over a structure of arrays).
// Prints ns per pair of each (medians of 15 interleaved pieces) and the
// largest difference of their forces.  Build and run (bench/NOTES.md):
//   g++ -std=c++11 -O2 -march=native -fno-math-errno -fopenmp-simd \
//       -I src/USER-LUBCONTACT bench/simd_forms.cpp -o /tmp/simd_forms && /tmp/simd_forms
// -fopt-info-vec-missed shows whether GCC vectorised the second loop.
#include "lubcontact_kernels.h"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>
using namespace LubContact;
constexpr int N = 4096;
struct Cols { std::vector<double> c[16]; Cols() { for (auto &v : c) v.assign(N, 0.0); } };
__attribute__((noinline)) void run_batch(Cols &in, Cols &out, const PairModel &m, const PairStep &s)
{
  for (int b = 0; b < N; b += BATCH_WIDTH) {
    auto L = [&](int k) { return load_batch(&in.c[k][b]); };
    PairState<Batch> p{{L(0), L(1), L(2)}, L(3), {L(4), L(5), L(6)}, {L(7), L(8), L(9)}, {L(10), L(11), L(12)}, {L(13), L(14), L(15)}};
    const PairResult<Batch> r = pair_forces(p, m, s);
    store_batch(&out.c[0][b], r.force.x); store_batch(&out.c[1][b], r.force.y); store_batch(&out.c[2][b], r.force.z);
    store_batch(&out.c[3][b], r.torque_i.x); store_batch(&out.c[4][b], r.torque_i.y); store_batch(&out.c[5][b], r.torque_i.z);
    store_batch(&out.c[6][b], r.history.x);
  }
}
__attribute__((noinline)) void run_omp(Cols &in, Cols &out, const PairModel &m, const PairStep &s)
{
  const double *c[16]; for (int k = 0; k < 16; k++) c[k] = in.c[k].data();
  double *o[7]; for (int k = 0; k < 7; k++) o[k] = out.c[k].data();
#pragma omp simd
  for (int i = 0; i < N; i++) {
    PairState<double> p{{c[0][i], c[1][i], c[2][i]}, c[3][i], {c[4][i], c[5][i], c[6][i]}, {c[7][i], c[8][i], c[9][i]}, {c[10][i], c[11][i], c[12][i]}, {c[13][i], c[14][i], c[15][i]}};
    const PairResult<double> r = pair_forces(p, m, s);
    o[0][i] = r.force.x; o[1][i] = r.force.y; o[2][i] = r.force.z;
    o[3][i] = r.torque_i.x; o[4][i] = r.torque_i.y; o[5][i] = r.torque_i.z; o[6][i] = r.history.x;
  }
}
int main()
{
  std::mt19937 g(1); std::uniform_real_distribution<double> u(-1, 1), gap(-0.005, 0.05);
  Cols in, out1, out2;
  for (int i = 0; i < N; i++) {
    double n[3] = {u(g), u(g), u(g)}; double l = std::sqrt(n[0]*n[0]+n[1]*n[1]+n[2]*n[2]);
    double r = 1.0 + gap(g);
    for (int k = 0; k < 3; k++) in.c[k][i] = r * n[k] / l;
    in.c[3][i] = r * r;
    for (int k = 4; k < 16; k++) in.c[k][i] = 0.1 * u(g);
  }
  PairStep s = default_pair_step();
  s.dt = 1e-3;
  s.update_history = true;
  PairModel m; set_coefficients(m, {0.1, 0.001, 0.05, 2e4, 5714.0, 0.2, 0.0}, s); set_radii(m, 0.5, 0.5, s);
  double tb[15], to[15];
  for (int rep = 0; rep < 15; rep++) {
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 50; k++) run_batch(in, out1, m, s);
    auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < 50; k++) run_omp(in, out2, m, s);
    auto t2 = std::chrono::steady_clock::now();
    tb[rep] = std::chrono::duration<double>(t1 - t0).count() / (50.0 * N) * 1e9;
    to[rep] = std::chrono::duration<double>(t2 - t1).count() / (50.0 * N) * 1e9;
  }
  std::sort(tb, tb + 15); std::sort(to, to + 15);
  double md = 0; for (int i = 0; i < N; i++) md = std::max(md, std::fabs(out1.c[0][i] - out2.c[0][i]));
  printf("ns per pair: batch %.2f  omp-simd %.2f  (medians of 15), max |dF| %.2e\n", tb[7], to[7], md);
}
