azt_test(io log_writer DEPS azt::io)
