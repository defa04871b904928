add_library(hal_bus INTERFACE)
