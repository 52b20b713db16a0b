// tracker.yaml: every parameter of the tracker, each with its default (see
// docs/tracker.md for the equation each one maps to). Unknown keys are errors.
#ifndef QMOCAP_TRACKER_PF_CONFIG_H_
#define QMOCAP_TRACKER_PF_CONFIG_H_

#include <nlohmann/json.hpp>
#include <string>

#include "tracker/pf/features.h"
#include "tracker/pf/hand_proposals.h"
#include "tracker/pf/likelihood.h"
#include "tracker/pf/particle_filter.h"

namespace qmocap::pf {

struct TrackerConfig {
  ParticleFilterOptions filter;  // filter.particles, filter.seed included
  FeatureOptions features;
  LikelihoodOptions likelihood;
  // filter.search.hand_proposals: candidates of the local search from the
  // hands' colour (hand_proposals.h).
  HandProposalOptions proposals;

  // Whether the hand-colour proposals run: enabled, and with the colour
  // term that gives them their references.
  bool HandProposalsOn() const {
    return proposals.enabled && likelihood.use_colour;
  }

  // The defaults of the shipped configuration.
  static TrackerConfig Defaults();
  void Check(const std::string& source = "tracker config") const;
};

// Reads `path` over the defaults; throws InputError naming file, key, line.
TrackerConfig LoadTrackerConfig(const std::string& path);
// Every parameter, in the tracker.yaml layout (angles in degrees where the
// file has them in degrees).
nlohmann::json ConfigToJson(const TrackerConfig& config);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_CONFIG_H_
