# Benchmarks (Google Benchmark). Figures and how they were measured:
# benchmarks/README.md.
azt_benchmark(kvh_csv DEPS azt::io)
azt_benchmark(allan DEPS azt::estimator)
