# A first version: builds fayin on Debian 12 with the project's own install step; the image runs the therapy server
# on port 8080 with its store in /var/lib/fayin (mount a volume there); `docker run IMAGE synth "zhī chī"` runs
# another subcommand instead. Not built here: no Docker engine runs on the development machines.
FROM debian:12
WORKDIR /opt/fayin
COPY . .
RUN bash deploy/install.sh && cmake --preset release && cmake --build --preset release
EXPOSE 8080
VOLUME /var/lib/fayin
ENTRYPOINT ["/opt/fayin/build/release/fayin"]
CMD ["serve", "--listen", "0.0.0.0:8080", "--db", "/var/lib/fayin/fayin.db", "--web", "/opt/fayin/web"]
