add_library(fayin_speech INTERFACE)
