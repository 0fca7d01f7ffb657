add_library(fayin_cli INTERFACE)
