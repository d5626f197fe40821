# Benchmarks (Google Benchmark). Figures and how they were measured:
# benchmarks/README.md.
