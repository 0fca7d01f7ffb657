# Deployment tests (docs/operations.md): Python 3 standard library only, each against the real fayin binary.
# deploy_backup_restore: fayin backup/restore and deploy/backup.sh on a live store; deploy_nginx: the committed
# deploy/nginx/fayin.conf in front of a real server, over TLS; deploy_dockerfile: the runtime image's packages
# against ldd, and its HEALTHCHECK; deploy_systemd_units: systemd-analyze verify and the unit's command lines.
find_program(FAYIN_PYTHON3 python3 REQUIRED)
foreach(name backup_restore nginx_proxy dockerfile systemd_units)
  add_test(NAME deploy_${name} COMMAND "${FAYIN_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.py" "$<TARGET_FILE:fayin>")
  set_tests_properties(deploy_${name} PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    ENVIRONMENT "FAYIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
