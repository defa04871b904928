#pragma once
// THE native bus profile: every message and signal the planner exchanges on
// its own 11-bit id block. This table is the single source of truth: the
// generic encoder/decoder (native.hpp), the typed structs, the DBC file
// (hal/dbc/uav_native.dbc, generated from here and compared byte for byte by
// a test) and the tables in docs/bus-protocol.md all come from it.
//
// Editing rules: keep each message's signal list in bit order; a periodic
// message's stale timeout is 3 periods; protected messages carry Counter at
// 48|4 and Crc8 at 56|8. validate_table() below enforces all of that at
// compile time.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/protocol/signal_table.hpp"

namespace hal::native {

using proto::Direction;
using proto::MessageDef;
using proto::SignalDef;
using proto::SignalKind;
using proto::ValueName;

inline constexpr std::uint16_t kDefaultIdBase = 0x300U;

namespace table_detail {

// The parts laid end to end (items) and where each begins in it: part i is
// items[begin[i]] .. items[begin[i + 1] - 1]. One list of the parts gives both.
template <typename T, std::size_t N, std::size_t P>
struct Flat {
  std::array<T, N> items;
  std::array<std::uint16_t, P + 1> begin;
};
template <typename T, std::size_t... Ns>
constexpr Flat<T, (Ns + ...), sizeof...(Ns)> flatten(const std::array<T, Ns>&... parts) {
  Flat<T, (Ns + ...), sizeof...(Ns)> out{};
  std::size_t at = 0;
  std::size_t k = 0;
  ((std::copy(parts.begin(), parts.end(), out.items.begin() + static_cast<std::ptrdiff_t>(at)), at += Ns,
    out.begin[++k] = static_cast<std::uint16_t>(at)),
   ...);
  return out;
}

// A value table whose raw codes are 0, 1, 2, ... in the order given, as every
// table here is numbered (and its enum in native.hpp).
template <typename... Names>
constexpr std::array<ValueName, sizeof...(Names)> numbered(const Names&... names) {
  std::int32_t raw = 0;
  return {{ValueName{raw++, names}...}};
}

// ---- value tables (DBC VAL_) -------------------------------------------------
inline constexpr auto kVtLimitsSource = numbered("LIVE", "FALLBACK_TABLE", "OVERRIDE");
inline constexpr auto kVtRequestType = numbered("RESEND", "REPLAN_NOW");
inline constexpr auto kVtAckStatus = numbered("ACCEPTED", "CRC_ERROR", "INCOMPLETE_TIMEOUT", "SEQUENCE_ERROR",
    "REJECTED_LIMITS", "REJECTED_FORMAT", "REJECTED_CAPACITY", "REJECTED_OTHER");
inline constexpr auto kVtEngineState = numbered("STOPPED", "STARTING", "RUNNING", "FAULT");
inline constexpr auto kVtPowerSource = numbered("MEASURED", "ECU_MODEL", "ESTIMATED", "NOT_AVAILABLE");
inline constexpr auto kVtFuelSource = numbered("GAUGED", "FLOW_INTEGRATED", "ESTIMATED", "NOT_AVAILABLE");
inline constexpr auto kVtOatSource = numbered("EXTERNAL_PROBE", "SENSOR_DIE", "ISA_ASSUMED", "NOT_AVAILABLE");
inline constexpr auto kVtNavStatus = numbered("INVALID", "DEGRADED", "VALID");
inline constexpr auto kVtReplanReason = numbered("START_OF_FLIGHT", "LIMITS_CHANGED", "ROUTE_VIOLATES_LIMITS",
    "NEW_GOAL", "FALLBACK_ENTERED", "OPERATOR_REQUEST", "ENGINE_OUT", "HOLD");
inline constexpr auto kVtCoordFrame = numbered("SCENARIO_LOCAL", "ENU_FROM_ORIGIN");
inline constexpr auto kVtPlannerState = numbered("INIT", "NOMINAL", "REPLANNING", "DEGRADED", "NO_SOLUTION", "FAULT",
    "ENGINE_OUT");
inline constexpr auto kVtHealth = numbered("OK", "WARNING", "ERROR", "CRITICAL");
inline constexpr auto kVtCanErrorState = numbered("ERROR_ACTIVE", "ERROR_WARNING", "ERROR_PASSIVE", "BUS_OFF",
    "LINK_DOWN");

// In the order of enum Vt below.
inline constexpr auto kVt =
    flatten(kVtLimitsSource, kVtRequestType, kVtAckStatus, kVtEngineState, kVtPowerSource, kVtFuelSource, kVtOatSource,
            kVtNavStatus, kVtReplanReason, kVtCoordFrame, kVtPlannerState, kVtHealth, kVtCanErrorState);
inline constexpr const auto& kValueNames = kVt.items;
inline constexpr const auto& kVtBegin = kVt.begin;
enum Vt : std::size_t {
  kLimitsSourceVt,
  kRequestTypeVt,
  kAckStatusVt,
  kEngineStateVt,
  kPowerSourceVt,
  kFuelSourceVt,
  kOatSourceVt,
  kNavStatusVt,
  kReplanReasonVt,
  kCoordFrameVt,
  kPlannerStateVt,
  kHealthVt,
  kCanErrorStateVt,
};
static_assert(kVtBegin.size() == kCanErrorStateVt + 2U, "one value table per Vt");

// ---- signal builders (keep the table rows short) -----------------------------
constexpr SignalDef value(const char* name, unsigned start, unsigned len, bool is_signed, double factor,
                          double offset, double min, double max, const char* unit, const char* rx,
                          const char* comment) {
  return SignalDef{name, static_cast<std::uint8_t>(start), static_cast<std::uint8_t>(len), is_signed,
                   SignalKind::kValue, factor, offset, min, max, unit, rx, 0, 0, comment};
}
constexpr SignalDef integer(const char* name, unsigned start, unsigned len, double min, double max, const char* rx,
                            const char* comment) {
  return SignalDef{name, static_cast<std::uint8_t>(start), static_cast<std::uint8_t>(len), false,
                   SignalKind::kInteger, 1.0, 0.0, min, max, "", rx, 0, 0, comment};
}
constexpr SignalDef enumeration(const char* name, unsigned start, unsigned len, Vt vt, const char* rx,
                                const char* comment) {
  const auto b = kVtBegin[vt];
  const auto n = static_cast<std::uint16_t>(kVtBegin[vt + 1] - b);
  return SignalDef{name, static_cast<std::uint8_t>(start), static_cast<std::uint8_t>(len), false,
                   SignalKind::kEnum, 1.0, 0.0, 0.0, static_cast<double>(kValueNames[kVtBegin[vt + 1] - 1U].raw),
                   "", rx, b, n, comment};
}
constexpr SignalDef flag(const char* name, unsigned start, const char* rx, const char* comment) {
  return SignalDef{name, static_cast<std::uint8_t>(start), 1, false, SignalKind::kFlag, 1.0, 0.0, 0.0, 1.0, "",
                   rx, 0, 0, comment};
}
constexpr SignalDef counter(const char* rx) {
  return SignalDef{"Counter", proto::kCounterStartBit, proto::kCounterLength, false, SignalKind::kCounter, 1.0, 0.0,
                   0.0, 15.0, "", rx, 0, 0, "rolling counter, +1 mod 16 per transmission of this id"};
}
constexpr SignalDef crc8(const char* rx) {
  return SignalDef{"Crc8", proto::kCrcStartBit, proto::kCrcLength, false, SignalKind::kCrc8, 1.0, 0.0, 0.0, 255.0,
                   "", rx, 0, 0, "CRC-8/SAE-J1850 over [id & 0xFF, id >> 8, data[0..6]]"};
}

inline constexpr const char* kToAp = "AUTOPILOT";
inline constexpr const char* kToPln = "PLANNER";

// ---- signals per message, in bit order ---------------------------------------
inline constexpr std::array<SignalDef, 9> kSigPlnLimitsA{{
    value("MaxClimbAngle", 0, 14, false, 0.01, 0, 0, 90, "deg", kToAp,
          "theta_max: steepest allowed climb or dive angle of a route segment"),
    value("MaxTurnAngle", 14, 15, false, 0.01, 0, 0, 180, "deg", kToAp,
          "beta_max: largest allowed heading change at an interior waypoint, at the filtered TAS capped at PlanningAirspeed"),
    value("MinSegmentLength", 29, 15, false, 1, 0, 0, 30000, "m", kToAp, "l_min: shortest allowed route segment"),
    integer("LimitsEpoch", 44, 4, 0, 15, kToAp, "+1 mod 16 whenever a published limit changes; same in LIMITS_B and ROUTE_HDR"),
    counter(kToAp),
    flag("LimitsValid", 52, kToAp, "1 = limits computed for the current state; 0 = do not use"),
    flag("Degraded", 53, kToAp, "1 = an input is stale or missing; limits come from the conservative fallback"),
    enumeration("LimitsSource", 54, 2, kLimitsSourceVt, kToAp, "where the limits came from"),
    crc8(kToAp),
}};
inline constexpr std::array<SignalDef, 7> kSigPlnLimitsB{{
    value("RangeRemaining", 0, 14, false, 100, 0, 0, 1600000, "m", kToAp, "R: still-air range on the remaining fuel"),
    value("EnduranceRemaining", 14, 12, false, 30, 0, 0, 122820, "s", kToAp, "t_d: endurance on the remaining fuel"),
    value("MaxClimbRate", 26, 8, false, 0.1, 0, 0, 25.4, "m/s", kToAp, "best sustained rate of climb at the current state"),
    value("PlanningAirspeed", 34, 14, false, 0.01, 0, 0, 163.82, "m/s", kToAp,
          "cruise true airspeed of the profile policy at this condition; the autopilot flies the route at this speed"),
    counter(kToAp),
    integer("LimitsEpoch", 52, 4, 0, 15, kToAp, "epoch of the limits set this frame belongs to (see LIMITS_A)"),
    crc8(kToAp),
}};
inline constexpr std::array<SignalDef, 4> kSigPlnRouteReq{{
    integer("RequestedRouteId", 0, 8, 0, 255, kToPln, "route to resend; 255 = the latest route"),
    enumeration("RequestType", 8, 4, kRequestTypeVt, kToPln, "RESEND the route or REPLAN_NOW"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 6> kSigPlnRouteAck{{
    integer("RouteId", 0, 8, 0, 255, kToPln, "route the acknowledgement refers to"),
    enumeration("AckStatus", 8, 4, kAckStatusVt, kToPln, "result of the receiver's checks"),
    integer("WaypointsReceived", 16, 8, 0, 255, kToPln, "waypoint frames assembled before the decision"),
    integer("ReceivedCrc16", 24, 16, 0, 65535, kToPln, "CRC-16 the receiver computed over what it received"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 11> kSigEngFast{{
    value("EngineSpeed", 0, 16, false, 0.125, 0, 0, 8000, "rpm", kToPln, "crankshaft speed (J1939 SPN 190 scaling)"),
    value("ShaftPower", 16, 16, false, 10, 0, 0, 650000, "W", kToPln, "shaft power delivered now"),
    value("Throttle", 32, 8, false, 0.4, 0, 0, 100, "%", kToPln, "throttle position (J1939 SPN 51 scaling)"),
    enumeration("EngineState", 40, 2, kEngineStateVt, kToPln, "DroneCAN ice.reciprocating.Status state coding"),
    enumeration("PowerSource", 42, 2, kPowerSourceVt, kToPln, "how ShaftPower was obtained"),
    flag("GeneralError", 44, kToPln, "ECU reports a general error"),
    flag("Detonation", 45, kToPln, "detonation observed"),
    flag("Misfire", 46, kToPln, "misfire observed"),
    flag("Overheat", 47, kToPln, "engine overheating"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigEngTemp{{
    value("CylHeadTempMax", 0, 16, false, 0.1, 0, 150, 800, "K", kToPln, "hottest cylinder head"),
    value("ExhaustGasTempMax", 16, 16, false, 0.1, 0, 150, 1500, "K", kToPln, "hottest exhaust gas"),
    value("OilTemp", 32, 16, false, 0.1, 0, 150, 500, "K", kToPln, "engine oil temperature"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 7> kSigEngAux{{
    value("MaxAvailablePower", 0, 16, false, 10, 0, 0, 650000, "W", kToPln,
          "shaft power available at full throttle in the current conditions"),
    value("FuelFlow", 16, 16, false, 0.1, 0, 0, 6000, "cm3/min", kToPln, "volumetric fuel flow (DroneCAN unit)"),
    value("CoolantTemp", 32, 16, false, 0.1, 0, 150, 500, "K", kToPln, "coolant temperature; NA on air-cooled engines"),
    counter(kToPln),
    flag("OilPressureLow", 52, kToPln, "oil pressure below nominal"),
    flag("FuelPressureLow", 53, kToPln, "fuel pressure below nominal"),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigFuelState{{
    value("FuelRemaining", 0, 20, false, 0.01, 0, 0, 10000, "kg", kToPln, "usable fuel mass on board"),
    enumeration("FuelSource", 20, 2, kFuelSourceVt, kToPln, "how FuelRemaining was obtained"),
    flag("FuelLow", 22, kToPln, "low-fuel warning from the fuel system"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigAirData{{
    value("StaticPressure", 0, 24, false, 0.1, 0, 1000, 120000, "Pa", kToPln, "static (ambient) pressure"),
    value("OutsideAirTemp", 24, 16, false, 0.01, 0, 150, 350, "K", kToPln, "static outside air temperature"),
    enumeration("OatSource", 40, 2, kOatSourceVt, kToPln, "where OutsideAirTemp comes from"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 6> kSigAirSpeed{{
    value("TrueAirspeed", 0, 16, false, 0.01, 0, 0, 300, "m/s", kToPln, "true airspeed"),
    value("IndicatedAirspeed", 16, 16, false, 0.01, 0, 0, 300, "m/s", kToPln, "indicated airspeed"),
    value("WindEast", 32, 8, true, 0.25, 0, -31.75, 31.75, "m/s", kToPln,
          "wind estimate (air data with navigation), east component of the air mass's velocity; NA when none"),
    value("WindNorth", 40, 8, true, 0.25, 0, -31.75, 31.75, "m/s", kToPln,
          "wind estimate, north component of the air mass's velocity; NA when none"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 4> kSigNavPos{{
    value("PositionEast", 0, 24, true, 0.01, 0, -80000, 80000, "m", kToPln, "east of the scenario origin"),
    value("PositionNorth", 24, 24, true, 0.01, 0, -80000, 80000, "m", kToPln, "north of the scenario origin"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigNavAlt{{
    value("PositionUp", 0, 20, false, 0.01, -1000, -1000, 9000, "m", kToPln, "altitude in the scenario frame"),
    value("Heading", 20, 16, false, 0.01, 0, 0, 360, "deg", kToPln,
          "ground-track heading, clockwise from north: atan2(v_east, v_north)"),
    enumeration("NavStatus", 36, 2, kNavStatusVt, kToPln, "quality of the navigation solution"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigNavVel{{
    value("VelocityEast", 0, 16, true, 0.01, 0, -300, 300, "m/s", kToPln, "ground velocity, east"),
    value("VelocityNorth", 16, 16, true, 0.01, 0, -300, 300, "m/s", kToPln, "ground velocity, north"),
    value("VelocityUp", 32, 16, true, 0.01, 0, -100, 100, "m/s", kToPln, "ground velocity, up"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 5> kSigMsnGoalH{{
    value("GoalEast", 0, 20, true, 0.1, 0, -50000, 50000, "m", kToPln, "mission goal, east"),
    value("GoalNorth", 20, 20, true, 0.1, 0, -50000, 50000, "m", kToPln, "mission goal, north"),
    integer("GoalId", 40, 8, 0, 255, kToPln, "pairs this frame with MSN_GOAL_V; a new id means a new goal"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 4> kSigMsnGoalV{{
    value("GoalUp", 0, 20, false, 0.01, -1000, -1000, 9000, "m", kToPln, "mission goal, altitude"),
    integer("GoalId", 20, 8, 0, 255, kToPln, "pairs this frame with MSN_GOAL_H"),
    counter(kToPln),
    crc8(kToPln),
}};
inline constexpr std::array<SignalDef, 8> kSigPlnRouteHdr{{
    integer("RouteId", 0, 8, 0, 254, kToAp, "route identifier (255 is reserved: 'latest' in ROUTE_REQ)"),
    integer("NumWaypoints", 8, 8, 1, 255, kToAp, "number of PLN_ROUTE_WP frames that follow"),
    integer("LimitsEpoch", 16, 4, 0, 15, kToAp, "epoch of the limits the route was planned under"),
    enumeration("ReplanReason", 20, 4, kReplanReasonVt, kToAp, "why this route was planned"),
    value("RouteLength", 24, 20, false, 1, 0, 0, 1000000, "m", kToAp, "3-D length of the polyline"),
    value("PlanTime", 44, 12, false, 0.01, 0, 0, 40, "s", kToAp, "planning time spent"),
    enumeration("CoordFrame", 56, 2, kCoordFrameVt, kToAp, "coordinate frame of the waypoints"),
    flag("EmergencyRoute", 58, kToAp,
         "1 = engine-out glide route: fly it with no thrust at PLN_LIMITS_B.PlanningAirspeed (best glide); "
         "the last waypoint is the approach gate of a landing site (or the off-field point)"),
}};
inline constexpr std::array<SignalDef, 2> kSigPlnRouteOrigin{{
    value("OriginLatitude", 0, 32, true, 1e-7, 0, -90, 90, "deg", kToAp, "WGS-84 latitude of the ENU origin"),
    value("OriginLongitude", 32, 32, true, 1e-7, 0, -180, 180, "deg", kToAp, "WGS-84 longitude of the ENU origin"),
}};
inline constexpr std::array<SignalDef, 4> kSigPlnRouteWp{{
    integer("WpIndex", 0, 8, 0, 254, kToAp, "0-based waypoint index, consecutive"),
    value("WpEast", 8, 20, true, 0.1, 0, -50000, 50000, "m", kToAp, "waypoint, east"),
    value("WpNorth", 28, 20, true, 0.1, 0, -50000, 50000, "m", kToAp, "waypoint, north"),
    value("WpUp", 48, 16, false, 0.125, -1000, -1000, 7000, "m", kToAp, "waypoint, altitude"),
}};
inline constexpr std::array<SignalDef, 3> kSigPlnRouteEnd{{
    integer("RouteId", 0, 8, 0, 254, kToAp, "must equal PLN_ROUTE_HDR.RouteId"),
    integer("NumWaypoints", 8, 8, 1, 255, kToAp, "must equal PLN_ROUTE_HDR.NumWaypoints"),
    integer("RouteCrc16", 16, 16, 0, 65535, kToAp,
            "CRC-16/CCITT-FALSE over the 8 data bytes of HDR, ORIGIN (if sent) and every WP, in order"),
}};
inline constexpr std::array<SignalDef, 17> kSigPlnHeartbeat{{
    value("Uptime", 0, 24, false, 1, 0, 0, 16777214, "s", kToAp, "time since the planner process started"),
    enumeration("PlannerState", 24, 4, kPlannerStateVt, kToAp, "planner mode"),
    enumeration("Health", 28, 2, kHealthVt, kToAp, "DroneCAN NodeStatus health coding"),
    enumeration("CanErrorState", 30, 3, kCanErrorStateVt, kToAp, "worst controller state seen since the last heartbeat"),
    flag("TxOverflowSeen", 33, kToAp, "a frame was dropped or retried on transmit since the last heartbeat"),
    flag("RxDropSeen", 34, kToAp, "received frames were lost (socket or controller) since the last heartbeat"),
    flag("HoldingLastRoute", 35, kToAp, "no route fits the current limits; the last valid route stays in force"),
    flag("StaleEngFast", 36, kToAp, "ENG_FAST stale"),
    flag("StaleEngTemp", 37, kToAp, "ENG_TEMP stale"),
    flag("StaleEngAux", 38, kToAp, "ENG_AUX stale"),
    flag("StaleFuel", 39, kToAp, "FUEL_STATE stale"),
    flag("StaleAirData", 40, kToAp, "AIR_DATA stale"),
    flag("StaleAirSpeed", 41, kToAp, "AIR_SPEED stale"),
    flag("StaleNav", 42, kToAp, "a NAV_* frame is stale"),
    flag("StaleGoal", 43, kToAp, "a MSN_GOAL_* frame is stale"),
    counter(kToAp),
    crc8(kToAp),
}};

// In message (MsgId) order.
inline constexpr auto kSig =
    flatten(kSigPlnLimitsA, kSigPlnLimitsB, kSigPlnRouteReq, kSigPlnRouteAck, kSigEngFast, kSigEngTemp, kSigEngAux,
            kSigFuelState, kSigAirData, kSigAirSpeed, kSigNavPos, kSigNavAlt, kSigNavVel, kSigMsnGoalH, kSigMsnGoalV,
            kSigPlnRouteHdr, kSigPlnRouteOrigin, kSigPlnRouteWp, kSigPlnRouteEnd, kSigPlnHeartbeat);
inline constexpr const auto& kSignals = kSig.items;
inline constexpr const auto& kSigBegin = kSig.begin;

constexpr MessageDef message(std::size_t i, const char* name, unsigned offset, unsigned dlc, Direction dir,
                             const char* tx, unsigned period_ms, bool e2e, const char* comment) {
  return MessageDef{name,
                    static_cast<std::uint8_t>(offset),
                    static_cast<std::uint8_t>(dlc),
                    dir,
                    tx,
                    static_cast<std::uint16_t>(period_ms),
                    static_cast<std::uint16_t>(3U * period_ms),
                    e2e,
                    kSigBegin[i],
                    static_cast<std::uint16_t>(kSigBegin[i + 1] - kSigBegin[i]),
                    comment};
}

inline constexpr Direction kOut = Direction::kFromPlanner;
inline constexpr Direction kIn = Direction::kToPlanner;

}  // namespace table_detail

// Message order here = MsgId order (native.hpp) = signal-block order above.
inline constexpr std::array<MessageDef, 20> kMessages{{
    table_detail::message(0, "PLN_LIMITS_A", 0x00, 8, table_detail::kOut, "PLANNER", 100, true,
                          "route-shape limits; also sent at once when they change"),
    table_detail::message(1, "PLN_LIMITS_B", 0x01, 8, table_detail::kOut, "PLANNER", 500, true,
                          "performance limits and the planning airspeed; also sent at once when they change"),
    table_detail::message(2, "PLN_ROUTE_REQ", 0x08, 8, table_detail::kIn, "AUTOPILOT", 0, true,
                          "autopilot asks for a route resend or an immediate replan"),
    table_detail::message(3, "PLN_ROUTE_ACK", 0x09, 8, table_detail::kIn, "AUTOPILOT", 0, true,
                          "autopilot's verdict on a route transfer"),
    table_detail::message(4, "ENG_FAST", 0x10, 8, table_detail::kIn, "ENGINE_ECU", 50, true,
                          "engine speed, shaft power, throttle, state"),
    table_detail::message(5, "ENG_TEMP", 0x11, 8, table_detail::kIn, "ENGINE_ECU", 200, true, "engine temperatures"),
    table_detail::message(6, "ENG_AUX", 0x12, 8, table_detail::kIn, "ENGINE_ECU", 200, true,
                          "available power, fuel flow, coolant, pressure warnings"),
    table_detail::message(7, "FUEL_STATE", 0x13, 8, table_detail::kIn, "ENGINE_ECU", 1000, true,
                          "fuel remaining (the planner derives current mass and range from it)"),
    table_detail::message(8, "AIR_DATA", 0x18, 8, table_detail::kIn, "AIR_DATA", 50, true,
                          "static pressure and outside air temperature"),
    table_detail::message(9, "AIR_SPEED", 0x19, 8, table_detail::kIn, "AIR_DATA", 100, true, "airspeeds"),
    table_detail::message(10, "NAV_POS", 0x1C, 8, table_detail::kIn, "AUTOPILOT", 100, true,
                          "horizontal position in the scenario frame"),
    table_detail::message(11, "NAV_ALT", 0x1D, 8, table_detail::kIn, "AUTOPILOT", 100, true,
                          "altitude, heading and solution status"),
    table_detail::message(12, "NAV_VEL", 0x1E, 8, table_detail::kIn, "AUTOPILOT", 100, true, "ground velocity"),
    table_detail::message(13, "MSN_GOAL_H", 0x28, 8, table_detail::kIn, "AUTOPILOT", 1000, true,
                          "mission goal, horizontal; periodic so a restarted planner learns it"),
    table_detail::message(14, "MSN_GOAL_V", 0x29, 8, table_detail::kIn, "AUTOPILOT", 1000, true,
                          "mission goal, altitude"),
    table_detail::message(15, "PLN_ROUTE_HDR", 0x20, 8, table_detail::kOut, "PLANNER", 0, false,
                          "route transfer: header (starts a transfer)"),
    table_detail::message(16, "PLN_ROUTE_ORIGIN", 0x21, 8, table_detail::kOut, "PLANNER", 0, false,
                          "route transfer: ENU origin, sent iff CoordFrame = ENU_FROM_ORIGIN"),
    table_detail::message(17, "PLN_ROUTE_WP", 0x22, 8, table_detail::kOut, "PLANNER", 0, false,
                          "route transfer: one waypoint per frame, index 0..N-1"),
    table_detail::message(18, "PLN_ROUTE_END", 0x23, 4, table_detail::kOut, "PLANNER", 0, false,
                          "route transfer: trailer with the transfer CRC-16"),
    table_detail::message(19, "PLN_HEARTBEAT", 0x3F, 8, table_detail::kOut, "PLANNER", 1000, true,
                          "planner liveness, state and health"),
}};

inline constexpr const auto& kSignals = table_detail::kSignals;
inline constexpr const auto& kValueNames = table_detail::kValueNames;

static_assert(proto::validate_table(kMessages, kSignals, kValueNames) == proto::TableError::kNone,
              "native bus table violates a structural rule (see validate_table)");
static_assert(table_detail::kSigBegin.back() == kSignals.size());

// DBC node names, in the order the DBC lists them.
inline constexpr std::array<const char*, 4> kNodes{{"PLANNER", "ENGINE_ECU", "AIR_DATA", "AUTOPILOT"}};

}  // namespace hal::native
