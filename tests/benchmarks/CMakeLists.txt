# Tests of benchmarks/ are added here.
