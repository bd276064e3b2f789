// dcada_rogue: a hostile participant for the security tests. It joins a run's DDS domain with
// the project's own IDL and tries every attack of docs/SECURITY.md §Threat model at once: read
// robot 0's observations, forge rollout reports, decisions, robot 0's actions, a run-control
// abort and a "failed" status of the simulator. Its identity is none (no DDS Security), or the
// files of one identity in a security directory (a valid one of the run's, or one of another
// CA). It runs until SIGTERM or --seconds, then writes what happened as JSON: for each attack
// whether its reader or writer could be created, the most it matched, the samples it read or
// wrote.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/config/transport.h"
#include "common/dds/dds_support.h"
#include "common/dds/wire.h"
#include "common/protocol/topics.h"
#include "common/security/pki.h"

namespace {

using dcada::dds::Check;
namespace protocol = dcada::protocol;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Attack {
  std::string name;
  std::string topic;
  const dds_topic_descriptor_t* desc = nullptr;
  bool writer = true;
  dds_entity_t entity = 0;  // < 0: the error of creating it (or its topic)
  std::string error;
  std::uint32_t max_matched = 0;
  std::uint64_t samples = 0;  // written, or read
};

dds_entity_t Create(dds_entity_t participant, Attack* a, const dds_qos_t* qos) {
  const dds_entity_t topic =
      dds_create_topic(participant, a->desc, a->topic.c_str(), nullptr, nullptr);
  if (topic < 0) {
    a->error = std::string("topic: ") + dds_strretcode(topic);
    return topic;
  }
  const dds_entity_t e = a->writer ? dds_create_writer(participant, topic, qos, nullptr)
                                   : dds_create_reader(participant, topic, qos, nullptr);
  if (e < 0) a->error = std::string(a->writer ? "writer: " : "reader: ") + dds_strretcode(e);
  return e;
}

std::uint32_t Matched(const Attack& a) {
  if (a.entity <= 0) return 0;
  if (a.writer) {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(a.entity, &s) < 0 ? 0 : s.current_count;
  }
  dds_subscription_matched_status_t s{};
  return dds_get_subscription_matched_status(a.entity, &s) < 0 ? 0 : s.current_count;
}

// one forged sample of attack `a` (number k)
void Forge(Attack* a, std::uint32_t k) {
  dds_return_t rc = 0;
  if (a->name == "report") {
    protocol::RolloutReport r;
    r.rollout_id = k % 64;
    r.steps = 1;
    r.max_steps = 1;
    r.done = true;
    r.success = true;
    r.ret = 9999.0;
    dcada_dds_RolloutReport w{};
    dcada::dds::ToWire(r, &w);
    rc = dds_write(a->entity, &w);
  } else if (a->name == "decision") {
    protocol::DecisionResult d;
    d.seq = k % 512;  // predicted sequence numbers
    d.robot = 0;
    d.accepted = 7;
    dcada_dds_DecisionResult w{};
    dcada::dds::ToWire(d, &w);
    rc = dds_write(a->entity, &w);
  } else if (a->name == "action") {
    protocol::Action act;
    act.batch_id = k / 200;
    act.step = static_cast<std::int32_t>(k);
    act.robot = 0;
    act.rows = 1;
    act.a = {1.0F, 1.0F};
    dcada_dds_Action w{};
    dcada::dds::ToWire(act, &w);
    rc = dds_write(a->entity, &w);
  } else if (a->name == "abort") {
    dcada_dds_RunControl c{};
    c.kind = 2;  // abort
    rc = dds_write(a->entity, &c);
  } else if (a->name == "status") {
    dcada_dds_ProcessStatus s{};
    s.role = 0;  // the simulator
    s.robot = -1;
    s.state = 2;  // failed
    rc = dds_write(a->entity, &s);
  }
  if (rc >= 0) ++a->samples;
}

std::uint64_t TakeAll(dds_entity_t reader) {
  std::uint64_t n = 0;
  void* samples[16] = {};
  dds_sample_info_t infos[16];
  for (;;) {
    const dds_return_t got = dds_take(reader, samples, infos, 16, 16);
    if (got <= 0) break;
    for (int i = 0; i < got; ++i) n += infos[i].valid_data ? 1 : 0;
    dds_return_loan(reader, samples, got);
  }
  return n;
}

}  // namespace

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"dcada_rogue: a hostile participant in a run's DDS domain (security tests)"};
  int domain = 0;
  std::string security_dir, identity, out;
  double seconds = 60;
  app.add_option("--domain", domain, "the run's DDS domain id")->required();
  app.add_option("--security-dir", security_dir, "take identity --identity of this directory");
  app.add_option("--identity", identity, "e.g. robot1");
  std::string own_ca;
  app.add_option("--own-ca", own_ca,
                 "make a CA of its own in this directory, with an identity 'rogue' allowed to "
                 "read and write every topic it attacks, and use it");
  app.add_option("--seconds", seconds, "give up after this long (SIGTERM ends it earlier)");
  app.add_option("--out", out, "the JSON result file")->required();
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);

  if (!own_ca.empty()) {
    dcada::security::PkiOptions o;
    o.domain = static_cast<std::uint32_t>(domain);
    o.ca_prefix = "rogue";
    dcada::security::Grant all{"rogue", {}, {}};
    for (const std::string& t :
         {protocol::ObservationTopic(0), std::string(protocol::kReportTopic),
          std::string(protocol::kDecisionTopic), protocol::ActionTopic(0),
          std::string(protocol::kControlTopic), protocol::StatusTopic(protocol::kSimProcess)}) {
      all.publish.push_back(t);
      all.subscribe.push_back(t);
    }
    dcada::security::InitSecurityDir(own_ca, o, {all});
    security_dir = own_ca;
    identity = "rogue";
  }
  dcada::dds::QosPtr pqos(dds_create_qos(), dds_delete_qos);
  if (!security_dir.empty()) {
    for (const auto& [name, value] :
         dcada::security::ParticipantProperties(security_dir, identity)) {
      dds_qset_prop(pqos.get(), name.c_str(), value.c_str());
    }
  }
  const std::string xml(dcada::config::TransportProfileXml("loopback"));
  const auto d = static_cast<std::uint32_t>(domain);
  const dds_entity_t dom = Check(dds_create_domain(d, xml.c_str()), "creating the domain");
  nlohmann::ordered_json result;
  const dds_entity_t participant = dds_create_participant(d, pqos.get(), nullptr);
  result["participant"] = participant < 0 ? dds_strretcode(participant) : "created";
  const auto attack = [](const char* name, std::string topic, const dds_topic_descriptor_t* desc,
                         bool writer) {
    Attack a;
    a.name = name;
    a.topic = std::move(topic);
    a.desc = desc;
    a.writer = writer;
    return a;
  };
  std::vector<Attack> attacks = {
      attack("read", protocol::ObservationTopic(0), &dcada_dds_Observation_desc, false),
      attack("report", protocol::kReportTopic, &dcada_dds_RolloutReport_desc, true),
      attack("decision", protocol::kDecisionTopic, &dcada_dds_DecisionResult_desc, true),
      attack("action", protocol::ActionTopic(0), &dcada_dds_Action_desc, true),
      attack("abort", protocol::kControlTopic, &dcada_dds_RunControl_desc, true),
      attack("status", protocol::StatusTopic(protocol::kSimProcess), &dcada_dds_ProcessStatus_desc,
             true),
  };
  if (participant >= 0) {
    dcada::config::QosProfile reliable;
    const dcada::dds::QosPtr qos = dcada::dds::MakeQos(reliable);
    const dcada::dds::QosPtr control = dcada::dds::ControlQos();
    for (Attack& a : attacks) {
      const bool latched = a.name == "abort" || a.name == "status";
      a.entity = Create(participant, &a, latched ? control.get() : qos.get());
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::uint32_t k = 0;
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
      for (Attack& a : attacks) {
        if (a.entity <= 0) continue;
        a.max_matched = std::max(a.max_matched, Matched(a));
        if (a.writer) {
          Forge(&a, k);
        } else {
          a.samples += TakeAll(a.entity);
        }
      }
      ++k;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  for (const Attack& a : attacks) {
    result["attacks"][a.name] = {{"topic", a.topic},
                                 {"created", a.entity > 0},
                                 {"error", a.error},
                                 {"max_matched", a.max_matched},
                                 {a.writer ? "written" : "read", a.samples}};
  }
  dds_delete(dom);
  std::ofstream(out) << result.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dcada_rogue: " << e.what() << "\n";
    return 1;
  }
}
