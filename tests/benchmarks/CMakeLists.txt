# tests for benchmarks
