#pragma once
// The onboard application's counters as JSON members, one list for every
// report that gives them (uav-planner's summary, the simulator's lockstep
// report), so that a counter added to firmware::AppCounters is reported the
// same way everywhere. Host code: `JsonWriter` is the tools' JSON writer
// (key(), unsigned_integer()); the caller opens and closes the object.
#include "firmware/app_types.hpp"

namespace firmware::linux_process {

template <class JsonWriter>
void app_counters_json(JsonWriter& j, const firmware::AppCounters& c) {
  j.key("steps").unsigned_integer(c.steps);
  j.key("rx_frames").unsigned_integer(c.rx_frames);
  j.key("rx_budget_hits").unsigned_integer(c.rx_budget_hits);
  j.key("rx_errors").unsigned_integer(c.rx_errors);
  j.key("limits_a_sent").unsigned_integer(c.limits_a_sent);
  j.key("limits_b_sent").unsigned_integer(c.limits_b_sent);
  j.key("heartbeats_sent").unsigned_integer(c.heartbeats_sent);
  j.key("tx_dropped").unsigned_integer(c.tx_dropped);
  j.key("tx_failed").unsigned_integer(c.tx_failed);
  j.key("replans_started").unsigned_integer(c.replans_started);
  j.key("routes_activated").unsigned_integer(c.routes_activated);
  j.key("no_solution").unsigned_integer(c.no_solution);
  j.key("routes_kept").unsigned_integer(c.routes_kept);
  j.key("holds_entered").unsigned_integer(c.holds_entered);
  j.key("hold_search_failures").unsigned_integer(c.hold_search_failures);
  j.key("route_transfers").unsigned_integer(c.route_transfers);
  j.key("acks_accepted").unsigned_integer(c.acks_accepted);
  j.key("acks_rejected").unsigned_integer(c.acks_rejected);
  j.key("route_requests").unsigned_integer(c.route_requests);
  j.key("limits_epochs").unsigned_integer(c.limits_epochs);
  j.key("fallback_entries").unsigned_integer(c.fallback_entries);
  j.key("bus_off_entries").unsigned_integer(c.bus_off_entries);
  j.key("link_down_entries").unsigned_integer(c.link_down_entries);
}

}  // namespace firmware::linux_process
