#pragma once
// Conversion between the protocol's plain structs (common/protocol/messages.h) and the generated
// DDS types (idl/dcada.idl): wire types stay at this edge. FromWire checks what a C struct
// cannot (enumeration ranges, sequence length) and returns false for a malformed sample, which
// the caller counts and drops.

#include "common/protocol/messages.h"
#include "dcada.h"

namespace dcada::dds {

void ToWire(const protocol::RolloutStart& m, dcada_dds_RolloutStart* w);
/// The wire sample borrows m's values (valid while m lives).
void ToWire(const protocol::Observation& m, dcada_dds_Observation* w);
void ToWire(const protocol::Action& m, dcada_dds_Action* w);
void ToWire(const protocol::RolloutAnnounce& m, dcada_dds_RolloutAnnounce* w);
void ToWire(const protocol::RolloutReturn& m, dcada_dds_RolloutReturn* w);
void ToWire(const protocol::DecisionResult& m, dcada_dds_DecisionResult* w);
void ToWire(const protocol::TeamEvent& m, dcada_dds_TeamEvent* w);
void ToWire(const protocol::RolloutReport& m, dcada_dds_RolloutReport* w);

bool FromWire(const dcada_dds_RolloutStart& w, protocol::RolloutStart* m);
bool FromWire(const dcada_dds_Observation& w, protocol::Observation* m);
bool FromWire(const dcada_dds_Action& w, protocol::Action* m);
bool FromWire(const dcada_dds_RolloutAnnounce& w, protocol::RolloutAnnounce* m);
bool FromWire(const dcada_dds_RolloutReturn& w, protocol::RolloutReturn* m);
bool FromWire(const dcada_dds_DecisionResult& w, protocol::DecisionResult* m);
bool FromWire(const dcada_dds_TeamEvent& w, protocol::TeamEvent* m);
bool FromWire(const dcada_dds_RolloutReport& w, protocol::RolloutReport* m);

}  // namespace dcada::dds
