# Inspection maths (issue 5): sections per second.
pipescan_add_bench(section_fit LIBS pipescan::core)
