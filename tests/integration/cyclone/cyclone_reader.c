/* A Cyclone DDS participant that reads sensor_msgs::msg::dds_::JointState_ from a topic
 * published by Fast DDS (hqp-test-pub or robot_state's joint_states mirror), as an independent
 * check of the wire format and of discovery. Network: the caller sets CYCLONEDDS_URI to a
 * loopback-only configuration (test_inspect_cyclone.sh).
 * usage: hqp_cyclone_reader DOMAIN TOPIC COUNT TIMEOUT_S
 * Prints the first sample and the number received; exit 0 once COUNT samples arrived, 1 on
 * timeout, 2 on bad arguments or a DDS error. */
#include <stdio.h>
#include <stdlib.h>

#include "JointState_ros2.h"
#include "dds/dds.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* topic_name = argv[2];
  const int want = atoi(argv[3]);
  const double timeout_s = atof(argv[4]);

  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-pp));
    return 2;
  }
  dds_entity_t topic = dds_create_topic(pp, &sensor_msgs_msg_dds__JointState__desc, topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "dds_create_topic: %s\n", dds_strretcode(-topic));
    return 2;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "dds_create_reader: %s\n", dds_strretcode(-reader));
    return 2;
  }
  dds_entity_t ws = dds_create_waitset(pp);
  dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, 0);

  int got = 0;
  const dds_time_t end = dds_time() + (dds_time_t)(timeout_s * 1e9);
  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  sensor_msgs_msg_dds__JointState_* msg = sensor_msgs_msg_dds__JointState___alloc();
  samples[0] = msg;
  while (got < want && dds_time() < end) {
    dds_waitset_wait_until(ws, NULL, 0, end);
    int n;
    while ((n = dds_take(reader, samples, info, 1, 1)) > 0) {
      if (!info[0].valid_data) continue;
      if (got == 0) {
        printf("cyclone: first sample on %s: stamp %d.%09u, %u joints", topic_name, msg->header.stamp.sec,
               msg->header.stamp.nanosec, msg->name._length);
        if (msg->name._length > 0 && msg->position._length > 0)
          printf(", %s = %g", msg->name._buffer[0], msg->position._buffer[0]);
        printf("\n");
      }
      ++got;
    }
  }
  printf("cyclone: %d sample(s) of %s received\n", got, topic_name);
  sensor_msgs_msg_dds__JointState__free(msg, DDS_FREE_ALL);
  dds_delete(pp);
  return got >= want ? 0 : 1;
}
