# A first version: builds fayin on Debian 12 with the project's own install step and runs the CLI demo.
FROM debian:12
WORKDIR /opt/fayin
COPY . .
RUN bash deploy/install.sh && cmake --preset release && cmake --build --preset release
ENTRYPOINT ["/opt/fayin/build/release/fayin"]
CMD ["--help"]
