# Each folder is its own library with its dependencies stated (as linked in its CMakeLists.txt); no cycles:
#   text   (bzip2)                  pinyin + Hanzi front end, phoneme inventory
#   synth  (text, Eigen)            sensors, dominance, blending, timing, trajectories
#   ema    (synth, Eigen, matio, json)  EMA readers, manifests, head correction, key frames, RMS evaluation
#   audio  (the standard library)   the one WAV reader (uploads and files; fuzzed) and the writer of mono 16-bit audio
#   speech (synth, text, audio, espeak)  espeak-ng audio + phoneme events, event alignment
#   mesh   (synth, Eigen, json)     head parts, procedural default head, OBJ/glTF io, manifests
#   store  (synth, text, ema, sqlite)  database, migrations, speakers, targets, recordings, cached head weights
#   auth   (store, text, sodium)    users, roles, argon2id passwords, sessions, child codes, rate limits, audit log
#   records (store, auth, text, audio)  children, error records, drills, assignments, plays; the §2 analysis
#   perception (store, text)        the §5 perception tests: statistics, seeded trial order, tests, answers, results
#   deform (mesh, synth, store; CGAL in one .cpp)  Sibson weights, DFFD frames, jaw, velum, weights cache (its SQL
#                                   in store/head_weights.cpp: no SQLite here)
#   pipeline (text, synth, speech, audio)  text -> timeline -> trajectories, the one path every caller takes
#   report (pipeline, synth, json)  trajectories as CSV, JSON, SVG for the CLI and the API
#   stream (mesh, deform, pipeline, store, report, audio, meshoptimizer)  clips: synthesized, deformed, quantized, encoded
#                                   once; their cache
#   render (stream, mesh, EGL, GLESv2, PNG)  headless EGL snapshots and contact sheets of clips; the render thread
#   http_core (json)                router, targets, JSON bodies, static files, MIME, origin rules (no Beast)
#   http   (http_core, Beast, OpenSSL)  listener, sessions, limits, metrics
#   ws     (stream, http)           WebSocket viewers: playback control, pacing, backpressure
#   rooms  (auth, http_core)        tele-rehab rooms: the hub (no Beast); rooms_ws (rooms, http) the live channel
#   api    (http_core, stream, store, auth, records, perception, rooms, render, report)  the JSON resources under
#                                   /api/v1 and the OpenAPI document
#   cli    (all of the above)       the subcommands
# The executable compiles main.cpp alone and links the libraries.
add_subdirectory(text)
add_subdirectory(synth)
add_subdirectory(ema)
add_subdirectory(mesh)
add_subdirectory(audio)
add_subdirectory(speech)
add_subdirectory(store)
add_subdirectory(auth)
add_subdirectory(records)
add_subdirectory(perception)
add_subdirectory(deform)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(stream)
add_subdirectory(render)
add_subdirectory(http)
add_subdirectory(ws)
add_subdirectory(rooms)
add_subdirectory(api)
add_subdirectory(cli)

add_executable(fayin main.cpp)
target_link_libraries(fayin PRIVATE fayin_cli)
# build/<preset>/fayin, the path the README and deploy/ scripts use.
set_target_properties(fayin PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
