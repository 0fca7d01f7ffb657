fayin_add_test(synth_tests
  SOURCES dominance_test.cpp synthesize_test.cpp default_timing_test.cpp speaker_table_test.cpp fitted_test.cpp
  LIBS fayin_synth fayin_store fayin_text)

# The default speaker's targets are derived from VocalTractLab's JD3 speaker in ../shared/reference
# (data/default_speaker/derive_targets.py, SOURCES.md): the embedded table must be what the derivation gives.
# Skipped (77) without ../shared.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME default_speaker_derivation
  COMMAND Python3::Interpreter "${PROJECT_SOURCE_DIR}/data/default_speaker/derive_targets.py" --check
          --jd3 "${FAYIN_SHARED_DIR}/reference/vocaltractlab/JD3.speaker")
set_tests_properties(default_speaker_derivation PROPERTIES SKIP_RETURN_CODE 77)
