add_library(sim_truth INTERFACE)
