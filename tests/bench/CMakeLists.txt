# benchmarks come next
