// SocketCAN backend against a fake kernel (injected syscalls): option order,
// filters, every open errno, receive with ancillary data, short reads, error
// frames and the bus state machine, transmit errno mapping. This machine has
// no AF_CAN, so the real syscalls are only checked for a clean "no CAN" status.
#include <gtest/gtest.h>

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>

#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "hal/linux/monotonic_clock.hpp"
#include "hal/port_drain.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace {

using namespace hal::socketcan;
using hal::BusState;
using hal::CanFrame;
using hal::RxStatus;
using hal::TxStatus;

struct Opt {
  int level;
  int name;
  std::vector<std::uint8_t> value;
};
struct RxItem {
  ssize_t ret = sizeof(can_frame);
  int err = 0;
  can_frame frame{};
  bool has_ts = false;
  timeval ts{};
  bool has_drops = false;
  std::uint32_t drops = 0;
  bool ctrunc = false;
};
struct WriteItem {
  ssize_t ret = sizeof(can_frame);
  int err = 0;
};

struct FakeKernel {
  int socket_errno = 0;
  int socket_type = 0;
  int socket_domain = 0;
  int socket_proto = 0;
  int ifindex_errno = 0;
  int flags_errno = 0;
  int mtu_errno = 0;
  short flags = IFF_UP | IFF_RUNNING;
  int mtu = 16;
  std::string ifname;
  int fail_level = -1;
  int fail_name = -1;
  int fail_errno = 0;
  int bind_errno = 0;
  sockaddr_can bound{};
  std::vector<std::string> calls;  // order of syscalls
  std::vector<Opt> opts;
  std::deque<RxItem> rx;
  std::deque<WriteItem> tx;
  std::vector<can_frame> written;
  int closes = 0;
};
FakeKernel* g = nullptr;

// One faked syscall: recorded in the call order, then failing with `err`
// (errno set, -1) unless it is 0; otherwise fill() gives the answer and the
// call returns `ok`.
template <typename Fill>
int answer(const char* call, int err, Fill fill, int ok = 0) {
  g->calls.push_back(call);
  if (err != 0) {
    errno = err;
    return -1;
  }
  fill();
  return ok;
}

int f_socket(int d, int t, int p) {
  g->socket_domain = d;
  g->socket_type = t;
  g->socket_proto = p;
  return answer("socket", g->socket_errno, [] {}, 42);
}
int f_setsockopt(int, int level, int name, const void* v, socklen_t len) {
  g->calls.push_back("setsockopt");
  if (level == g->fail_level && name == g->fail_name) {
    errno = g->fail_errno;
    return -1;
  }
  const auto* b = static_cast<const std::uint8_t*>(v);
  g->opts.push_back(Opt{level, name, b == nullptr ? std::vector<std::uint8_t>{} : std::vector<std::uint8_t>(b, b + len)});
  return 0;
}
int f_ioctl(int, unsigned long req, void* arg) {
  auto* ifr = static_cast<ifreq*>(arg);
  if (req == SIOCGIFINDEX) {
    g->ifname = ifr->ifr_name;
    return answer("SIOCGIFINDEX", g->ifindex_errno, [ifr] { ifr->ifr_ifindex = 7; });
  }
  if (req == SIOCGIFFLAGS) {
    return answer("SIOCGIFFLAGS", g->flags_errno, [ifr] { ifr->ifr_flags = g->flags; });
  }
  if (req == SIOCGIFMTU) {
    return answer("SIOCGIFMTU", g->mtu_errno, [ifr] { ifr->ifr_mtu = g->mtu; });
  }
  errno = EINVAL;
  return -1;
}
int f_bind(int, const sockaddr* a, socklen_t len) {
  if (len == sizeof(sockaddr_can)) std::memcpy(&g->bound, a, sizeof g->bound);
  return answer("bind", g->bind_errno, [] {});
}
ssize_t f_recvmsg(int, msghdr* m, int flags) {
  EXPECT_NE(flags & MSG_DONTWAIT, 0);
  if (g->rx.empty()) {
    errno = EAGAIN;
    return -1;
  }
  RxItem it = g->rx.front();
  g->rx.pop_front();
  if (it.ret < 0) {
    errno = it.err;
    return -1;
  }
  EXPECT_GE(m->msg_iov[0].iov_len, sizeof(can_frame));
  std::memcpy(m->msg_iov[0].iov_base, &it.frame, sizeof it.frame);
  // Ancillary data as the kernel lays it out.
  const std::size_t room = m->msg_controllen;
  std::size_t used = 0;
  cmsghdr* c = room >= sizeof(cmsghdr) ? CMSG_FIRSTHDR(m) : nullptr;
  if (it.has_ts && c != nullptr) {
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_TIMESTAMP;
    c->cmsg_len = CMSG_LEN(sizeof(timeval));
    std::memcpy(CMSG_DATA(c), &it.ts, sizeof it.ts);
    used += CMSG_SPACE(sizeof(timeval));
    m->msg_controllen = used;
    c = CMSG_NXTHDR(m, c);
    m->msg_controllen = room;
  }
  if (it.has_drops && c != nullptr) {
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SO_RXQ_OVFL;
    c->cmsg_len = CMSG_LEN(sizeof(std::uint32_t));
    std::memcpy(CMSG_DATA(c), &it.drops, sizeof it.drops);
    used += CMSG_SPACE(sizeof(std::uint32_t));
  }
  m->msg_controllen = used;
  m->msg_flags = it.ctrunc ? MSG_CTRUNC : 0;
  return it.ret;
}
ssize_t f_write(int, const void* b, std::size_t n) {
  EXPECT_EQ(n, sizeof(can_frame));
  WriteItem w{};
  if (!g->tx.empty()) {
    w = g->tx.front();
    g->tx.pop_front();
  }
  if (w.ret < 0) {
    errno = w.err;
    return -1;
  }
  can_frame f{};
  std::memcpy(&f, b, sizeof f);
  g->written.push_back(f);
  return w.ret;
}
int f_close(int) {
  ++g->closes;
  return 0;
}
const SysCalls kFake{f_socket, f_setsockopt, f_ioctl, f_bind, f_recvmsg, f_write, f_close};

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override { g = &k; }
  void TearDown() override { g = nullptr; }
  SocketCanConfig cfg(const char* ifname = "vcan0") {
    SocketCanConfig c{};
    c.interface = ifname;
    return c;
  }
  RxItem data_frame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    RxItem it{};
    it.frame.can_id = id;
    it.frame.len = static_cast<std::uint8_t>(bytes.size());
    std::size_t i = 0;
    for (auto b : bytes) it.frame.data[i++] = b;
    return it;
  }
  RxItem error_frame(canid_t cls, std::array<std::uint8_t, 8> d = {}) {
    RxItem it{};
    it.frame.can_id = CAN_ERR_FLAG | cls;
    it.frame.len = CAN_ERR_DLC;
    std::memcpy(it.frame.data, d.data(), 8);
    return it;
  }
  const Opt* find_opt(int level, int name) const {
    for (const Opt& o : k.opts) {
      if (o.level == level && o.name == name) return &o;
    }
    return nullptr;
  }
  FakeKernel k;
};

bool kernel_match(const can_filter& f, canid_t rx) { return (rx & f.can_mask) == (f.can_id & f.can_mask); }

TEST_F(SocketCan, OpenSetsEveryOptionBeforeBind) {
  SocketCanPort p(kFake);
  SocketCanConfig c = cfg();
  c.extra_filters[0] = dronecan_message_filter(1120);
  c.extra_filters[1] = j1939_pgn_filter(61444);
  c.extra_filter_count = 2;
  c.rcvbuf_bytes = 65536;
  ASSERT_EQ(p.open(c), OpenStatus::kOk);
  EXPECT_EQ(p.readiness_fd(), 42);
  EXPECT_EQ(p.ifindex(), 7);
  EXPECT_EQ(k.ifname, "vcan0");
  EXPECT_EQ(k.socket_domain, PF_CAN);
  EXPECT_EQ(k.socket_proto, CAN_RAW);
  EXPECT_EQ(k.socket_type, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC);
  ASSERT_FALSE(k.calls.empty());
  EXPECT_EQ(k.calls.back(), "bind");  // every option came first
  EXPECT_EQ(k.bound.can_family, AF_CAN);
  EXPECT_EQ(k.bound.can_ifindex, 7);

  const Opt* fo = find_opt(SOL_CAN_RAW, CAN_RAW_FILTER);
  ASSERT_NE(fo, nullptr);
  ASSERT_EQ(fo->value.size(), 3 * sizeof(can_filter));
  can_filter fl[3];
  std::memcpy(fl, fo->value.data(), sizeof fl);
  EXPECT_EQ(fl[0].can_id, 0x300U);
  EXPECT_EQ(fl[0].can_mask, CAN_EFF_FLAG | CAN_RTR_FLAG | 0x7C0U);  // candump 300:C00007C0
  // Kernel semantics: the native filter takes the block, nothing else.
  EXPECT_TRUE(kernel_match(fl[0], 0x300));
  EXPECT_TRUE(kernel_match(fl[0], 0x33F));
  EXPECT_FALSE(kernel_match(fl[0], 0x340));
  EXPECT_FALSE(kernel_match(fl[0], 0x2FF));
  EXPECT_FALSE(kernel_match(fl[0], CAN_EFF_FLAG | 0x12345310));  // 29-bit, same low 11 bits
  EXPECT_FALSE(kernel_match(fl[0], CAN_RTR_FLAG | 0x310));
  // The pitfall the EFF/RTR bits avoid: a plain 11-bit mask lets 29-bit frames in.
  EXPECT_TRUE(kernel_match(can_filter{0x300, 0x7C0}, CAN_EFF_FLAG | 0x12345310));
  // DroneCAN ice.reciprocating.Status (1120) from any node, messages only.
  EXPECT_TRUE(kernel_match(fl[1], CAN_EFF_FLAG | 0x10046014));   // prio 16, node 20 (docs/can-notes.md A)
  EXPECT_FALSE(kernel_match(fl[1], CAN_EFF_FLAG | 0x10040415));  // StaticPressure 1028
  EXPECT_FALSE(kernel_match(fl[1], CAN_EFF_FLAG | 0x100460A0));  // service bit set
  EXPECT_FALSE(kernel_match(fl[1], 0x014));                       // 11-bit
  // J1939 EEC1 from any priority/source.
  EXPECT_TRUE(kernel_match(fl[2], CAN_EFF_FLAG | 0x0CF00400));
  EXPECT_TRUE(kernel_match(fl[2], CAN_EFF_FLAG | 0x18F00417));
  EXPECT_FALSE(kernel_match(fl[2], CAN_EFF_FLAG | 0x18FEEE00));  // ET1

  const Opt* eo = find_opt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER);
  ASSERT_NE(eo, nullptr);
  can_err_mask_t em = 0;
  std::memcpy(&em, eo->value.data(), sizeof em);
  EXPECT_EQ(em, CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF |
                    CAN_ERR_RESTARTED | CAN_ERR_CNT);
  EXPECT_EQ(em & CAN_ERR_BUSERROR, 0U);  // flood risk: off
  int v = 0;
  ASSERT_NE(find_opt(SOL_SOCKET, SO_RXQ_OVFL), nullptr);
  std::memcpy(&v, find_opt(SOL_SOCKET, SO_RXQ_OVFL)->value.data(), sizeof v);
  EXPECT_EQ(v, 1);
  ASSERT_NE(find_opt(SOL_SOCKET, SO_TIMESTAMP), nullptr);
  ASSERT_NE(find_opt(SOL_CAN_RAW, CAN_RAW_LOOPBACK), nullptr);
  std::memcpy(&v, find_opt(SOL_CAN_RAW, CAN_RAW_LOOPBACK)->value.data(), sizeof v);
  EXPECT_EQ(v, 1);
  ASSERT_NE(find_opt(SOL_SOCKET, SO_RCVBUF), nullptr);
  EXPECT_EQ(p.open(c), OpenStatus::kAlreadyOpen);
  p.close();
  EXPECT_EQ(k.closes, 1);
  EXPECT_EQ(p.readiness_fd(), -1);
}

TEST_F(SocketCan, SendOnlySocketHasNoFilters) {
  SocketCanPort p(kFake);
  SocketCanConfig c = cfg();
  c.native_block = false;
  c.kernel_timestamps = false;
  ASSERT_EQ(p.open(c), OpenStatus::kOk);
  const Opt* fo = find_opt(SOL_CAN_RAW, CAN_RAW_FILTER);
  ASSERT_NE(fo, nullptr);
  EXPECT_TRUE(fo->value.empty());  // setsockopt(NULL, 0): receive nothing
  EXPECT_EQ(find_opt(SOL_SOCKET, SO_TIMESTAMP), nullptr);
}

TEST_F(SocketCan, OpenErrorsAreNamedWithErrno) {
  struct Case {
    const char* what;
    void (*arrange)(FakeKernel&);
    OpenStatus want;
    int want_errno;
  };
  const Case cases[] = {
      {"no AF_CAN", [](FakeKernel& x) { x.socket_errno = EAFNOSUPPORT; }, OpenStatus::kNoCanSupport, EAFNOSUPPORT},
      {"no CAN_RAW", [](FakeKernel& x) { x.socket_errno = EPROTONOSUPPORT; }, OpenStatus::kNoCanSupport,
       EPROTONOSUPPORT},
      {"fd limit", [](FakeKernel& x) { x.socket_errno = EMFILE; }, OpenStatus::kSocketFailed, EMFILE},
      {"missing if", [](FakeKernel& x) { x.ifindex_errno = ENODEV; }, OpenStatus::kNoSuchInterface, ENODEV},
      {"ifindex other", [](FakeKernel& x) { x.ifindex_errno = EPERM; }, OpenStatus::kInterfaceQueryFailed, EPERM},
      {"flags fail", [](FakeKernel& x) { x.flags_errno = EIO; }, OpenStatus::kInterfaceQueryFailed, EIO},
      {"if down", [](FakeKernel& x) { x.flags = 0; }, OpenStatus::kInterfaceDown, ENETDOWN},
      {"mtu fail", [](FakeKernel& x) { x.mtu_errno = EIO; }, OpenStatus::kInterfaceQueryFailed, EIO},
      {"ethernet", [](FakeKernel& x) { x.mtu = 1500; }, OpenStatus::kNotCanInterface, ENODEV},
      {"filter", [](FakeKernel& x) { x.fail_level = SOL_CAN_RAW; x.fail_name = CAN_RAW_FILTER; x.fail_errno = EINVAL; },
       OpenStatus::kFilterFailed, EINVAL},
      {"err filter",
       [](FakeKernel& x) { x.fail_level = SOL_CAN_RAW; x.fail_name = CAN_RAW_ERR_FILTER; x.fail_errno = EINVAL; },
       OpenStatus::kErrorFilterFailed, EINVAL},
      {"rxq ovfl",
       [](FakeKernel& x) { x.fail_level = SOL_SOCKET; x.fail_name = SO_RXQ_OVFL; x.fail_errno = ENOPROTOOPT; },
       OpenStatus::kOptionFailed, ENOPROTOOPT},
      {"timestamp",
       [](FakeKernel& x) { x.fail_level = SOL_SOCKET; x.fail_name = SO_TIMESTAMP; x.fail_errno = ENOPROTOOPT; },
       OpenStatus::kOptionFailed, ENOPROTOOPT},
      {"bind nodev", [](FakeKernel& x) { x.bind_errno = ENODEV; }, OpenStatus::kNotCanInterface, ENODEV},
      {"bind down", [](FakeKernel& x) { x.bind_errno = ENETDOWN; }, OpenStatus::kInterfaceDown, ENETDOWN},
      {"bind other", [](FakeKernel& x) { x.bind_errno = EADDRNOTAVAIL; }, OpenStatus::kBindFailed, EADDRNOTAVAIL},
  };
  for (const Case& c : cases) {
    k = FakeKernel{};
    c.arrange(k);
    SocketCanPort p(kFake);
    EXPECT_EQ(p.open(cfg()), c.want) << c.what;
    EXPECT_EQ(p.last_errno(), c.want_errno) << c.what << " " << errno_name(p.last_errno());
    EXPECT_FALSE(p.is_open()) << c.what;
    EXPECT_EQ(k.closes, c.want == OpenStatus::kNoCanSupport || c.want == OpenStatus::kSocketFailed ? 0 : 1)
        << c.what << ": the socket must be closed exactly once";
    EXPECT_STRNE(to_string(c.want), "unknown");
    CanFrame f{};
    EXPECT_EQ(p.receive(f), RxStatus::kError);
    EXPECT_EQ(p.send(f), TxStatus::kFailed);
  }
  EXPECT_STREQ(errno_name(EAFNOSUPPORT), "EAFNOSUPPORT");
  EXPECT_STREQ(errno_name(ENETDOWN), "ENETDOWN");
}

TEST_F(SocketCan, ConfigErrorsNeedNoSyscall) {
  SocketCanPort p(kFake);
  EXPECT_EQ(p.open(cfg("")), OpenStatus::kBadInterfaceName);
  EXPECT_EQ(p.open(cfg("a234567890123456")), OpenStatus::kBadInterfaceName);  // 16 > IFNAMSIZ-1
  SocketCanConfig c = cfg();
  c.interface = nullptr;
  EXPECT_EQ(p.open(c), OpenStatus::kBadInterfaceName);
  c = cfg();
  c.extra_filter_count = kMaxExtraFilters + 1;
  EXPECT_EQ(p.open(c), OpenStatus::kTooManyFilters);
  EXPECT_TRUE(k.calls.empty());
  EXPECT_EQ(p.open(cfg("a23456789012345")), OpenStatus::kOk);  // 15 characters is the limit
}

TEST(SocketCanReal, ThisKernelReportsAClearStatus) {
  // Real syscalls. On the project machines the kernel has no CAN: EAFNOSUPPORT.
  // Where CAN exists (VM, developer box) the interface may be missing, down or up.
  SocketCanPort p;
  SocketCanConfig c{};
  c.interface = "vcan0";
  const OpenStatus s = p.open(c);
  if (s == OpenStatus::kNoCanSupport) {
    EXPECT_EQ(p.last_errno(), EAFNOSUPPORT);
  } else {
    EXPECT_TRUE(s == OpenStatus::kOk || s == OpenStatus::kNoSuchInterface || s == OpenStatus::kInterfaceDown)
        << to_string(s) << " " << errno_name(p.last_errno());
  }
}

TEST_F(SocketCan, ReceiveWithTimestampAndDropCounter) {
  hal::ManualClock clock(5'000'000'000ULL);
  SocketCanPort p(kFake, &clock);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  RxItem a = data_frame(0x310, {0x80, 0xA2, 0x0A, 0x0F, 0x9B, 0x02, 0x03, 0x0A});
  a.has_ts = true;
  a.ts = timeval{1700000000, 250};
  a.has_drops = true;
  a.drops = 0;
  RxItem b = data_frame(0x311, {1, 2, 3});
  b.has_drops = true;
  b.drops = 5;  // 5 frames lost since the last read
  RxItem c = data_frame(0x312, {});
  c.has_drops = true;
  c.drops = 7;
  k.rx = {a, b, c};
  CanFrame f{};
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x310U);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 0x0A);
  EXPECT_EQ(f.timestamp_ns, 5'000'000'000ULL);  // monotonic, from the port's clock
  EXPECT_EQ(p.last_kernel_time_ns(), 1700000000ULL * 1'000'000'000ULL + 250'000ULL);
  EXPECT_EQ(p.counters().rx_overflow, 0U);
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.len, 3);
  EXPECT_EQ(f.data[3], 0);  // bytes beyond len are zero
  EXPECT_EQ(p.counters().rx_overflow, 5U);
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(p.counters().rx_overflow, 7U);
  EXPECT_EQ(p.stats().kernel_drops, 7U);
  EXPECT_EQ(p.counters().rx_frames, 3U);
  EXPECT_EQ(p.receive(f), RxStatus::kEmpty);
}

TEST_F(SocketCan, DropCounterWrapsAndFirstReportCounts) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  RxItem a = data_frame(0x310, {1});
  a.has_drops = true;
  a.drops = 0xFFFFFFFEU;  // the socket already lost frames before our first read
  RxItem b = a;
  b.drops = 1;  // wrapped: +3
  k.rx = {a, b};
  CanFrame f{};
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(p.counters().rx_overflow, 0xFFFFFFFEULL);
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(p.counters().rx_overflow, 0xFFFFFFFEULL + 3U);
}

TEST_F(SocketCan, WithoutClockTheKernelTimestampIsUsed) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  RxItem a = data_frame(0x310, {1});
  a.has_ts = true;
  a.ts = timeval{12, 345678};
  k.rx = {a};
  CanFrame f{};
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.timestamp_ns, 12'345'678'000ULL);
}

TEST_F(SocketCan, ReceiveErrnoPaths) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  RxItem eintr{};
  eintr.ret = -1;
  eintr.err = EINTR;
  RxItem down{};
  down.ret = -1;
  down.err = ENETDOWN;
  RxItem other{};
  other.ret = -1;
  other.err = EBADF;
  k.rx = {eintr, data_frame(0x310, {1}), down, data_frame(0x311, {2}), other};
  CanFrame f{};
  EXPECT_EQ(p.receive(f), RxStatus::kFrame);  // EINTR retried inside the call
  EXPECT_EQ(p.stats().interrupted, 1U);
  EXPECT_EQ(p.receive(f), RxStatus::kError);
  EXPECT_EQ(p.bus_state(), BusState::kLinkDown);
  EXPECT_EQ(p.last_errno(), ENETDOWN);
  EXPECT_EQ(p.stats().link_down_events, 1U);
  EXPECT_EQ(p.receive(f), RxStatus::kFrame);  // traffic again: link back
  EXPECT_EQ(p.bus_state(), BusState::kErrorActive);
  EXPECT_EQ(p.receive(f), RxStatus::kError);
  EXPECT_EQ(p.last_errno(), EBADF);
  EXPECT_EQ(p.bus_state(), BusState::kErrorActive);
  EXPECT_EQ(p.stats().rx_errors, 2U);
  EXPECT_EQ(p.receive(f), RxStatus::kEmpty);
}

TEST_F(SocketCan, ShortAndOversizedReadsAreSkippedAndCounted) {
  SocketCanPort p(kFake);
  SocketCanConfig c = cfg();
  c.max_reads_per_receive = 4;
  ASSERT_EQ(p.open(c), OpenStatus::kOk);
  RxItem shortread = data_frame(0x310, {1, 2, 3, 4, 5, 6, 7, 8});
  shortread.ret = 8;
  RxItem fd = data_frame(0x310, {1});
  fd.ret = 72;  // a CAN FD sized read
  RxItem badlen = data_frame(0x310, {1});
  badlen.frame.len = 9;
  k.rx = {shortread, fd, badlen, data_frame(0x312, {9})};
  CanFrame f{};
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);  // the three bad reads skipped in the same call
  EXPECT_EQ(f.id, 0x312U);
  EXPECT_EQ(p.counters().rx_invalid, 3U);
  // Only bad reads: the call stops at its bound and says empty, leaving the rest.
  k.rx = {shortread, shortread, shortread, shortread, shortread, data_frame(0x313, {})};
  EXPECT_EQ(p.receive(f), RxStatus::kEmpty);
  EXPECT_EQ(p.stats().receive_bound_hits, 1U);
  EXPECT_EQ(p.counters().rx_invalid, 7U);
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x313U);
  RxItem trunc = data_frame(0x314, {});
  trunc.ctrunc = true;
  k.rx = {trunc};
  ASSERT_EQ(p.receive(f), RxStatus::kFrame);
  EXPECT_EQ(p.stats().control_truncated, 1U);
}

TEST_F(SocketCan, ErrorFramesDriveTheBusStateMachine) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  CanFrame f{};
  auto step = [&](RxItem it) {
    k.rx = {it};
    EXPECT_EQ(p.receive(f), RxStatus::kFrame);
    EXPECT_TRUE(f.is_error());
    return p.bus_state();
  };
  EXPECT_EQ(step(error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_WARNING})), BusState::kErrorWarning);
  EXPECT_EQ(step(error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE})), BusState::kErrorPassive);
  EXPECT_EQ(step(error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE})), BusState::kErrorActive);
  EXPECT_EQ(step(error_frame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 100, 3})), BusState::kErrorWarning);
  EXPECT_EQ(p.stats().tx_error_counter, 100);
  EXPECT_EQ(step(error_frame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 5, 140})), BusState::kErrorPassive);
  EXPECT_EQ(step(error_frame(CAN_ERR_BUSOFF)), BusState::kBusOff);
  EXPECT_EQ(p.counters().bus_off_events, 1U);
  EXPECT_EQ(step(error_frame(CAN_ERR_BUSOFF)), BusState::kBusOff);
  EXPECT_EQ(p.counters().bus_off_events, 1U);  // one event, not one per frame
  // While bus-off, controller reports do not pretend to recover; only a restart does.
  EXPECT_EQ(step(error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE})), BusState::kBusOff);
  EXPECT_EQ(step(error_frame(CAN_ERR_RESTARTED)), BusState::kErrorActive);
  EXPECT_EQ(p.stats().restarts, 1U);
  EXPECT_EQ(step(error_frame(CAN_ERR_BUSOFF)), BusState::kBusOff);
  EXPECT_EQ(p.counters().bus_off_events, 2U);
  EXPECT_EQ(step(error_frame(CAN_ERR_RESTARTED)), BusState::kErrorActive);
  // Controller FIFO overflow: at least one frame lost, counted.
  step(error_frame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_OVERFLOW}));
  EXPECT_EQ(p.stats().controller_rx_overflow, 1U);
  EXPECT_EQ(p.counters().rx_overflow, 1U);
  step(error_frame(CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT | CAN_ERR_TRX));
  EXPECT_EQ(p.stats().error_class[0], 1U);  // TX_TIMEOUT
  EXPECT_EQ(p.stats().error_class[3], 1U);  // PROT
  EXPECT_EQ(p.stats().error_class[4], 1U);  // TRX
  EXPECT_EQ(p.stats().error_class[5], 1U);  // ACK
  EXPECT_EQ(p.stats().error_class[6], 3U);  // BUSOFF x3
  EXPECT_EQ(p.counters().error_frames, 13U);  // 13 error frames injected above
  EXPECT_EQ(p.counters().rx_frames, 0U);  // error frames are not data frames
}

TEST_F(SocketCan, TransmitErrnoMapping) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  CanFrame f{};
  f.id = 0x300;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 + i);
  EXPECT_EQ(p.send(f), TxStatus::kOk);
  ASSERT_EQ(k.written.size(), 1U);
  EXPECT_EQ(k.written[0].can_id, 0x300U);
  EXPECT_EQ(k.written[0].len, 8);
  EXPECT_EQ(k.written[0].data[7], 0x17);
  EXPECT_EQ(p.counters().tx_frames, 1U);

  k.tx = {WriteItem{-1, ENOBUFS}, WriteItem{-1, EAGAIN}, WriteItem{-1, EINTR}};
  EXPECT_EQ(p.send(f), TxStatus::kRetryLater);
  EXPECT_EQ(p.last_errno(), ENOBUFS);
  EXPECT_EQ(p.send(f), TxStatus::kRetryLater);
  EXPECT_EQ(p.send(f), TxStatus::kRetryLater);
  EXPECT_EQ(p.counters().tx_retry, 3U);
  EXPECT_EQ(p.bus_state(), BusState::kErrorActive);

  k.tx = {WriteItem{-1, ENETDOWN}};
  EXPECT_EQ(p.send(f), TxStatus::kFailed);
  EXPECT_EQ(p.bus_state(), BusState::kLinkDown);
  EXPECT_EQ(p.send(f), TxStatus::kOk);  // the kernel accepts again: link back up
  EXPECT_EQ(p.bus_state(), BusState::kErrorActive);
  k.tx = {WriteItem{-1, ENXIO}, WriteItem{-1, EINVAL}, WriteItem{5, 0}};
  EXPECT_EQ(p.send(f), TxStatus::kFailed);
  EXPECT_EQ(p.last_errno(), ENXIO);
  EXPECT_EQ(p.bus_state(), BusState::kLinkDown);
  EXPECT_EQ(p.stats().link_down_events, 2U);
  EXPECT_EQ(p.send(f), TxStatus::kFailed);
  EXPECT_EQ(p.last_errno(), EINVAL);
  EXPECT_EQ(p.send(f), TxStatus::kFailed);  // short write
  EXPECT_EQ(p.stats().short_writes, 1U);
  EXPECT_EQ(p.counters().tx_failed, 4U);

  // Frames that never reach the kernel.
  const std::size_t before = k.written.size();
  CanFrame bad = f;
  bad.len = 9;
  EXPECT_EQ(p.send(bad), TxStatus::kFailed);
  bad = f;
  bad.id = 0x900;  // 11-bit id above 7FF without the EFF flag
  EXPECT_EQ(p.send(bad), TxStatus::kFailed);
  bad = f;
  bad.id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;  // error frames only with allow_error_frame_tx
  EXPECT_EQ(p.send(bad), TxStatus::kFailed);
  EXPECT_EQ(k.written.size(), before);
  p.note_tx_dropped();
  EXPECT_EQ(p.counters().tx_dropped, 1U);
}

TEST_F(SocketCan, SimulatorMayInjectErrorFrames) {
  SocketCanPort p(kFake);
  SocketCanConfig c = cfg();
  c.allow_error_frame_tx = true;
  ASSERT_EQ(p.open(c), OpenStatus::kOk);
  CanFrame e{};
  e.id = hal::kCanErrFlag | hal::kCanErrBusOff;
  e.len = 8;
  EXPECT_EQ(p.send(e), TxStatus::kOk);
  ASSERT_EQ(k.written.size(), 1U);
  EXPECT_EQ(k.written[0].can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
}

TEST_F(SocketCan, DrainReadsUntilEagainWithinTheBuffer) {
  SocketCanPort p(kFake);
  ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  for (int i = 0; i < 5; ++i) k.rx.push_back(data_frame(static_cast<canid_t>(0x310 + i), {1}));
  std::array<CanFrame, 3> buf{};
  hal::DrainResult r = hal::drain(p, buf);
  EXPECT_EQ(r.frames, 3U);
  EXPECT_EQ(r.last, RxStatus::kFrame);  // buffer full, more waiting
  EXPECT_EQ(buf[2].id, 0x312U);
  r = hal::drain(p, buf);
  EXPECT_EQ(r.frames, 2U);
  EXPECT_EQ(r.last, RxStatus::kEmpty);  // EAGAIN reached
  RxItem down{};
  down.ret = -1;
  down.err = ENETDOWN;
  k.rx = {data_frame(0x310, {}), down, data_frame(0x311, {})};
  r = hal::drain(p, buf);
  EXPECT_EQ(r.frames, 1U);
  EXPECT_EQ(r.last, RxStatus::kError);
  EXPECT_EQ(p.bus_state(), BusState::kLinkDown);
}

TEST_F(SocketCan, DestructorClosesOnce) {
  {
    SocketCanPort p(kFake);
    ASSERT_EQ(p.open(cfg()), OpenStatus::kOk);
  }
  EXPECT_EQ(k.closes, 1);
}

TEST(MonotonicClock, NeverGoesBackwards) {
  const MonotonicClock c;
  std::uint64_t last = c.now_ns();
  EXPECT_GT(last, 0U);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t t = c.now_ns();
    EXPECT_GE(t, last);
    last = t;
  }
}

}  // namespace
