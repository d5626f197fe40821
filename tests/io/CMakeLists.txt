azt_test(io log_writer DEPS azt::io)
azt_test(io axis_remap DEPS azt::io)
azt_test(io kvh_csv DEPS azt::io)
azt_test(io gnuplot DEPS azt::io)
