# seek deployed: a fleet across network namespaces (hosts with their own addresses), and the
# container fleet from deploy/containers. They run the release binaries once; the asan preset
# leaves them out (SEEK_DEPLOY_TESTS=OFF), having nothing to add by starting hosts again.
add_test(NAME deploy.netns_fleet_across_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_fleet_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.netns_fleet_across_hosts PROPERTIES
  LABELS "deploy;process" TIMEOUT 300 SKIP_RETURN_CODE 77)
# Builds the images from the release binaries and runs the compose fleet through kills: minutes,
# and a machine's worth of processes, so it runs alone.
add_test(NAME deploy.container_fleet_through_kills
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/container_fleet_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.container_fleet_through_kills PROPERTIES
  LABELS "deploy;container" TIMEOUT 1500 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The Kubernetes manifests render (kubectl kustomize works offline; validating against the API
# needs a cluster, and deploy/kubernetes/check-manifests.py checks the schema by hand).
find_program(KUBECTL kubectl)
if(KUBECTL)
  add_test(NAME deploy.kubernetes_manifests_render
           COMMAND bash -c "set -o pipefail; ${KUBECTL} kustomize ${PROJECT_SOURCE_DIR}/deploy/kubernetes | grep -c '^kind:' | grep -qx 14")
  set_tests_properties(deploy.kubernetes_manifests_render PROPERTIES LABELS deploy TIMEOUT 60)
endif()
