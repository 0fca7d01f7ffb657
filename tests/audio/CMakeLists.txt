# The WAV reader and writer, alone (the upload rules are pinned through records::check_wav in tests/records).
fayin_add_test(audio_tests SOURCES wav_test.cpp LIBS fayin_audio)
