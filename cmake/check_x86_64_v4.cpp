// Exit status 0 when this CPU runs x86-64-v4 code (the AVX-512 subsets GCC's -march=x86-64-v4
// enables: F, BW, CD, DQ, VL, on top of the x86-64-v3 features). Used by CMakeLists.txt.
int main() {
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi2");
  const bool v4 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  return v3 && v4 ? 0 : 1;
}
