# A fleet on one host: two planners, one aggregator and three robot cells on the compose network.
# DDS discovers by multicast on that network (deploy/cyclonedds/lan.xml), so a restarted
# container is found again whatever address it gets; the agents balance their plan requests
# over both planners (client side, round robin) and move to the other when one is gone.
#
#   deploy/containers/build-images --local-base        # or --base for a registry's bookworm-slim
#   SEEK_DATA=/tmp/seek-fleet podman-compose -f deploy/containers/compose.yaml up -d
#   podman exec seek-aggregator seekctl stats --server 127.0.0.1:50052
#
# SEEK_DATA is a folder for the aggregator's store and each cell's journal (made writable for the
# images' user, uid 10001); SEEK_SKILL the skill the cells run; SEEK_TRIALS each cell's campaign.
x-planner: &planner
  image: localhost/seek-planner:latest
  command: ["--metrics", "off"]
x-cell: &cell
  image: localhost/seek-cell:latest
  depends_on: [seek-planner-1, seek-planner-2, seek-aggregator]
  environment:
    SEEK_DDS_CONFIG: /etc/seek/cyclonedds/lan.xml
    SEEK_FLEET: compose
    SEEK_SIM_ARGS: "--trials ${SEEK_TRIALS:-10} --start-centre 0,0.004 --start-radius 0.002"

services:
  seek-planner-1:
    <<: *planner
    container_name: seek-planner-1
  seek-planner-2:
    <<: *planner
    container_name: seek-planner-2
  seek-aggregator:
    image: localhost/seek-aggregator:latest
    container_name: seek-aggregator
    command: ["--metrics", "off"]
    environment:
      SEEK_DDS_CONFIG: /etc/seek/cyclonedds/lan.xml
      SEEK_FLEET: compose
    volumes: ["${SEEK_DATA:-./data}/aggregator:/var/lib/seek"]
  seek-cell-1:
    <<: *cell
    container_name: seek-cell-1
    command: ["--robot-id", "cell-1", "--planner", "seek-planner-1:50051,seek-planner-2:50051",
                     "--planner-patience", "120", "--ack-wait", "30", "--skill", "/etc/seek/skill.json", "--samples", "200"]
    volumes: ["${SEEK_DATA:-./data}/cell-1:/var/lib/seek", "${SEEK_SKILL:-../../tests/fixtures/skills/example_skill.json}:/etc/seek/skill.json:ro"]
  seek-cell-2:
    <<: *cell
    container_name: seek-cell-2
    command: ["--robot-id", "cell-2", "--planner", "seek-planner-1:50051,seek-planner-2:50051",
              "--planner-patience", "120", "--ack-wait", "30", "--skill", "/etc/seek/skill.json", "--samples", "200"]
    volumes: ["${SEEK_DATA:-./data}/cell-2:/var/lib/seek", "${SEEK_SKILL:-../../tests/fixtures/skills/example_skill.json}:/etc/seek/skill.json:ro"]
  seek-cell-3:
    <<: *cell
    container_name: seek-cell-3
    command: ["--robot-id", "cell-3", "--planner", "seek-planner-1:50051,seek-planner-2:50051",
              "--planner-patience", "120", "--ack-wait", "30", "--skill", "/etc/seek/skill.json", "--samples", "200"]
    volumes: ["${SEEK_DATA:-./data}/cell-3:/var/lib/seek", "${SEEK_SKILL:-../../tests/fixtures/skills/example_skill.json}:/etc/seek/skill.json:ro"]
