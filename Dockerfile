# A first version: builds fayin on Debian 12 with the project's own install step; the image runs `fayin` (default: --help;
# e.g. `docker run IMAGE synth "zhī chī"`).
FROM debian:12
WORKDIR /opt/fayin
COPY . .
RUN bash deploy/install.sh && cmake --preset release && cmake --build --preset release
ENTRYPOINT ["/opt/fayin/build/release/fayin"]
CMD ["--help"]
