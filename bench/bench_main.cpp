// parvis_bench: every bench_<kernel>.cpp registers its cases from a static registrar; this main
// runs them with Google Benchmark's usual flags (--benchmark_filter, --benchmark_format=json, ...).
#include <benchmark/benchmark.h>

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
