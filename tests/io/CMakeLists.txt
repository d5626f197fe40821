azt_test(io log_writer DEPS azt::io)
azt_test(io gnuplot DEPS azt::io)
