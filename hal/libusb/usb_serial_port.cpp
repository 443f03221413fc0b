#include "hal/libusb/usb_serial_port.hpp"

#include <libusb.h>
#include <sys/time.h>
#include <time.h>

#include <cstdio>
#include <cstring>
#include <deque>
#include <vector>

namespace dss::hal::usb {

namespace {

constexpr std::uint16_t kFtdiVendor = 0x0403;
constexpr int kInBufferBytes = 512;
constexpr int kOutBufferBytes = 512;
constexpr unsigned kControlTimeoutMs = 200;
constexpr std::size_t kMaxQueuedIn = 256;

std::uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

std::string hex4(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v);
  return b;
}

UsbStatus map_error(int rc) {
  switch (rc) {
    case LIBUSB_SUCCESS: return UsbStatus::kOk;
    case LIBUSB_ERROR_TIMEOUT: return UsbStatus::kTimeout;
    case LIBUSB_ERROR_PIPE: return UsbStatus::kStall;
    case LIBUSB_ERROR_NO_DEVICE: return UsbStatus::kNoDevice;
    default: return UsbStatus::kError;
  }
}

}  // namespace

// The libusb transfer layer: one IN transfer kept submitted, one OUT transfer at a time.
struct UsbSerialPort::Impl final : UsbTransport {
  libusb_context* ctx = nullptr;
  libusb_device_handle* handle = nullptr;
  std::vector<int> claimed;
  std::uint8_t ep_in = 0, ep_out = 0;
  BridgeConfig bridge_cfg{};
  std::unique_ptr<UsbBridge> bridge;
  libusb_transfer* in_xfer = nullptr;
  libusb_transfer* out_xfer = nullptr;
  bool in_active = false, out_active = false, gone = false;
  std::deque<std::vector<std::uint8_t>> in_queue;
  std::uint8_t in_buf[kInBufferBytes] = {};
  std::uint8_t out_buf[kOutBufferBytes] = {};

  static void LIBUSB_CALL on_in(libusb_transfer* x) {
    auto* self = static_cast<Impl*>(x->user_data);
    self->in_active = false;
    if (x->status == LIBUSB_TRANSFER_NO_DEVICE) {
      self->gone = true;
      return;
    }
    if (x->status == LIBUSB_TRANSFER_CANCELLED) return;
    if (x->status == LIBUSB_TRANSFER_COMPLETED && x->actual_length > 0) {
      if (self->in_queue.size() >= kMaxQueuedIn) self->in_queue.pop_front();  // reader too slow
      self->in_queue.emplace_back(x->buffer, x->buffer + x->actual_length);
    }
    if (x->status == LIBUSB_TRANSFER_STALL) libusb_clear_halt(self->handle, self->ep_in);
    if (libusb_submit_transfer(x) == 0) self->in_active = true;
    else self->gone = true;
  }
  static void LIBUSB_CALL on_out(libusb_transfer* x) {
    auto* self = static_cast<Impl*>(x->user_data);
    self->out_active = false;
    if (x->status == LIBUSB_TRANSFER_NO_DEVICE) self->gone = true;
  }

  void pump() {
    timeval zero{0, 0};
    libusb_handle_events_timeout_completed(ctx, &zero, nullptr);
  }

  UsbStatus control_out(const ControlRequest& r, std::span<const std::uint8_t> data) override {
    if (gone || !handle) return UsbStatus::kNoDevice;
    std::uint8_t buf[64];
    const std::size_t n = std::min(data.size(), sizeof buf);
    std::memcpy(buf, data.data(), n);
    const int rc = libusb_control_transfer(handle, r.request_type, r.request, r.value, r.index, buf,
                                           static_cast<std::uint16_t>(n), kControlTimeoutMs);
    if (rc >= 0) return UsbStatus::kOk;
    if (rc == LIBUSB_ERROR_NO_DEVICE) gone = true;
    return map_error(rc);
  }
  UsbXfer bulk_in(std::span<std::uint8_t> buf) override {
    pump();
    if (!in_queue.empty()) {
      std::vector<std::uint8_t>& front = in_queue.front();
      const std::size_t n = std::min(buf.size(), front.size());
      std::memcpy(buf.data(), front.data(), n);
      in_queue.pop_front();
      return {UsbStatus::kOk, n};
    }
    if (gone) return {UsbStatus::kNoDevice, 0};
    return {UsbStatus::kOk, 0};
  }
  UsbXfer bulk_out(std::span<const std::uint8_t> buf) override {
    pump();
    if (gone) return {UsbStatus::kNoDevice, 0};
    if (out_active) return {UsbStatus::kBusy, 0};
    const std::size_t n = std::min(buf.size(), sizeof out_buf);
    std::memcpy(out_buf, buf.data(), n);
    libusb_fill_bulk_transfer(out_xfer, handle, ep_out, out_buf, static_cast<int>(n), on_out, this, 1000);
    const int rc = libusb_submit_transfer(out_xfer);
    if (rc != 0) {
      if (rc == LIBUSB_ERROR_NO_DEVICE) gone = true;
      return {map_error(rc), 0};
    }
    out_active = true;
    return {UsbStatus::kOk, n};
  }
};

UsbSerialPort::UsbSerialPort() : impl_(std::make_unique<Impl>()) {}

UsbSerialPort::~UsbSerialPort() {
  detach();
  if (impl_->ctx) libusb_exit(impl_->ctx);
}

BridgeCounters UsbSerialPort::counters() const {
  BridgeCounters c = past_;
  if (impl_->bridge) {
    const BridgeCounters& b = impl_->bridge->counters();
    c.overruns += b.overruns, c.parity_errors += b.parity_errors, c.framing_errors += b.framing_errors;
    c.breaks += b.breaks, c.stalls += b.stalls, c.unplugs += b.unplugs;
  }
  return c;
}

void UsbSerialPort::detach() {
  Impl& m = *impl_;
  if (!m.handle) return;
  if (m.in_active && m.in_xfer) libusb_cancel_transfer(m.in_xfer);
  if (m.out_active && m.out_xfer) libusb_cancel_transfer(m.out_xfer);
  for (int i = 0; i < 100 && (m.in_active || m.out_active); ++i) {
    timeval tv{0, 10'000};
    libusb_handle_events_timeout_completed(m.ctx, &tv, nullptr);
  }
  if (m.in_xfer) libusb_free_transfer(m.in_xfer);
  if (m.out_xfer) libusb_free_transfer(m.out_xfer);
  m.in_xfer = m.out_xfer = nullptr;
  for (int ifc : m.claimed) libusb_release_interface(m.handle, ifc);
  m.claimed.clear();
  libusb_close(m.handle);
  m.handle = nullptr;
  if (m.bridge) past_ = counters();
  m.bridge.reset();
  m.in_queue.clear();
  m.gone = false;
}

// Finds the device, claims its interfaces, starts the IN transfer, applies the settings.
IoStatus UsbSerialPort::attach() {
  Impl& m = *impl_;
  if (!m.ctx) {
    const int rc = libusb_init(&m.ctx);
    if (rc != 0) {
      m.ctx = nullptr;
      error_ = std::string("cannot initialise libusb: ") + libusb_strerror(static_cast<libusb_error>(rc));
      return IoStatus::kError;
    }
  }
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(m.ctx, &list);
  const std::string want = hex4(sel_.vendor_id) + ":" + hex4(sel_.product_id) +
                           (sel_.serial.empty() ? "" : " serial " + sel_.serial);
  if (n < 0) {
    error_ = std::string("cannot list USB devices: ") + libusb_strerror(static_cast<libusb_error>(n));
    return IoStatus::kError;
  }
  libusb_device_handle* h = nullptr;
  libusb_device* dev = nullptr;
  int matched_no_serial = 0;
  for (ssize_t i = 0; i < n && !h; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
    if (d.idVendor != sel_.vendor_id || d.idProduct != sel_.product_id) continue;
    libusb_device_handle* cand = nullptr;
    if (libusb_open(list[i], &cand) != 0) {
      error_ = "USB device " + want + " found but cannot be opened (permissions? try a udev rule)";
      continue;
    }
    if (!sel_.serial.empty()) {
      unsigned char sn[128] = {};
      if (d.iSerialNumber == 0 ||
          libusb_get_string_descriptor_ascii(cand, d.iSerialNumber, sn, sizeof sn) < 0 ||
          sel_.serial != reinterpret_cast<const char*>(sn)) {
        ++matched_no_serial;
        libusb_close(cand);
        continue;
      }
    }
    h = cand;
    dev = list[i];
  }
  if (!h) {
    libusb_free_device_list(list, 1);
    if (error_.empty() || error_.find("cannot be opened") == std::string::npos)
      error_ = "no USB device " + want + " attached (" + std::to_string(n) + " USB device" +
               (n == 1 ? "" : "s") + " seen" +
               (matched_no_serial ? ", " + std::to_string(matched_no_serial) + " with another serial" : "") + ")";
    return IoStatus::kDisconnected;
  }
  // Interfaces and endpoints.
  libusb_config_descriptor* cfg = nullptr;
  if (libusb_get_active_config_descriptor(dev, &cfg) != 0) {
    libusb_free_device_list(list, 1);
    libusb_close(h);
    error_ = "USB device " + want + ": cannot read its configuration";
    return IoStatus::kError;
  }
  libusb_device_descriptor dd{};
  libusb_get_device_descriptor(dev, &dd);
  const bool ftdi = dd.idVendor == kFtdiVendor;
  int data_ifc = -1, comm_ifc = -1;
  std::uint8_t ep_in = 0, ep_out = 0;
  std::size_t max_packet = 64;
  for (int i = 0; i < cfg->bNumInterfaces; ++i) {
    if (cfg->interface[i].num_altsetting < 1) continue;
    const libusb_interface_descriptor& a = cfg->interface[i].altsetting[0];
    if (a.bInterfaceClass == LIBUSB_CLASS_COMM && comm_ifc < 0) comm_ifc = a.bInterfaceNumber;
    const bool data_class = ftdi ? (data_ifc < 0) : a.bInterfaceClass == LIBUSB_CLASS_DATA;
    if (!data_class) continue;
    std::uint8_t in = 0, out = 0;
    std::size_t mp = 64;
    for (int e = 0; e < a.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = a.endpoint[e];
      if ((ep.bmAttributes & 0x03) != LIBUSB_TRANSFER_TYPE_BULK) continue;
      if (ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) in = ep.bEndpointAddress, mp = ep.wMaxPacketSize;
      else out = ep.bEndpointAddress;
    }
    if (in && out) data_ifc = a.bInterfaceNumber, ep_in = in, ep_out = out, max_packet = mp;
  }
  libusb_free_config_descriptor(cfg);
  libusb_free_device_list(list, 1);
  if (data_ifc < 0 || (!ftdi && comm_ifc < 0)) {
    libusb_close(h);
    error_ = "USB device " + want + " is neither an FTDI bridge nor CDC-ACM";
    return IoStatus::kUnsupported;
  }
  libusb_set_auto_detach_kernel_driver(h, 1);
  std::vector<int> ifcs{data_ifc};
  if (!ftdi && comm_ifc != data_ifc) ifcs.push_back(comm_ifc);
  for (int ifc : ifcs) {
    const int rc = libusb_claim_interface(h, ifc);
    if (rc != 0) {
      for (int c : m.claimed) libusb_release_interface(h, c);
      m.claimed.clear();
      libusb_close(h);
      error_ = "USB device " + want + ": cannot claim interface " + std::to_string(ifc) + ": " +
               libusb_strerror(static_cast<libusb_error>(rc));
      return IoStatus::kError;
    }
    m.claimed.push_back(ifc);
  }
  m.handle = h;
  m.ep_in = ep_in;
  m.ep_out = ep_out;
  m.gone = false;
  m.bridge_cfg.kind = ftdi ? BridgeKind::kFtdi : BridgeKind::kCdcAcm;
  m.bridge_cfg.control_interface = static_cast<std::uint16_t>(ftdi ? 0 : comm_ifc);
  m.bridge_cfg.max_packet = max_packet;
  m.bridge = std::make_unique<UsbBridge>(m, m.bridge_cfg);
  m.in_xfer = libusb_alloc_transfer(0);
  m.out_xfer = libusb_alloc_transfer(0);
  libusb_fill_bulk_transfer(m.in_xfer, h, ep_in, m.in_buf, kInBufferBytes, Impl::on_in, &m, 0);
  if (libusb_submit_transfer(m.in_xfer) == 0) m.in_active = true;
  const IoStatus st = m.bridge->configure(settings_);
  if (st != IoStatus::kOk) {
    error_ = "USB device " + want + " refused the line settings (" + to_string(st) + ")";
    detach();
    return st == IoStatus::kDisconnected ? st : IoStatus::kUnsupported;
  }
  error_.clear();
  return IoStatus::kOk;
}

IoStatus UsbSerialPort::open(const UsbSelector& sel, const LineSettings& settings) {
  detach();
  sel_ = sel;
  settings_ = settings;
  return attach();
}

bool UsbSerialPort::try_reopen() {
  if (sel_.vendor_id == 0 && sel_.product_id == 0) return false;
  const std::uint64_t now = monotonic_us();
  if (last_attempt_us_ != 0 && now - last_attempt_us_ < reopen_interval_us) return false;
  last_attempt_us_ = now;
  if (attach() != IoStatus::kOk) return false;
  ++reconnects_;
  return true;
}

IoResult UsbSerialPort::read(std::span<std::uint8_t> rx) {
  if (!impl_->bridge && !try_reopen()) return {IoStatus::kDisconnected, 0};
  const IoResult r = impl_->bridge->read(rx);
  if (r.status == IoStatus::kDisconnected) detach();
  return r;
}

IoResult UsbSerialPort::write(std::span<const std::uint8_t> tx) {
  if (!impl_->bridge && !try_reopen()) return {IoStatus::kDisconnected, 0};
  const IoResult r = impl_->bridge->write(tx);
  if (r.status == IoStatus::kDisconnected) detach();
  return r;
}

IoStatus UsbSerialPort::configure(const LineSettings& settings) {
  settings_ = settings;
  if (!impl_->bridge) return IoStatus::kDisconnected;
  return impl_->bridge->configure(settings);
}

void UsbSerialPort::discard_input() {
  if (impl_->bridge) impl_->bridge->discard_input();
}

}  // namespace dss::hal::usb
