add_library(fayin_store INTERFACE)
