# benchmarks: one Google Benchmark program per measured piece.
