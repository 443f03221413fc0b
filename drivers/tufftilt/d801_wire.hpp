#pragma once
// Every wire-protocol assumption of the Jewell Instruments Tuff Tilt Digital inclinometer (the
// project's "D801"), in one place. [public] = from the maker's published manual (B-06-1006);
// [assumed] = not in the public record, ours to define: check against the unit's manual, here
// and nowhere else.
//
// Link [public]: RS-232, 9600 8N1, ASCII.
// Command [public]: "*" tt ss <CMD> CR LF; tt = target id (99 addresses any unit), ss = source id
//   (00), e.g. "*9900XY\r\n".
// Replies [public]: one line per XY command, ended by CR LF, in the format chosen with SO-:
//   SIM (default): "$<x>,<y>,<t>,<sn>"  e.g. "$-00.920,-00.210,030.045,N1212"
//                  X tilt deg, Y tilt deg, temperature degC, serial number
//   XDR (SO-XDR):  "$YXXDR,A,<y>,D,N,A,<x>,D,E,C,<t>,C,T-<sn>*hh"
//                  NMEA XDR: Y (north) first, then X (east); the unit letter after each angle is
//                  D (degrees) or M (microradians); hh = XOR of the characters between '$' and
//                  '*', two hex digits. Example "...,C,T-N1212*57".
//   Errors come back as a text line starting "ERR", e.g. "ERR XY-SO BAD PARAMETER".
//   Setting commands (SO-XDR, XYC-OFF, ...) reply nothing.
// Modes [public]: XYC-OFF polled (one reply per XY), XYC0 / XYC1 / XYC2 continuous output.
// [assumed] Echo: the unit may echo each command line; "ECHO-OFF" turns that off. Echoed lines
//   (they start with '*') are recognised and skipped either way.
// [assumed] Range: the sensor's ±50° span is enforced on both axes; a reading beyond it is
//   reported out of range, not delivered. Temperature plausible within [-55, +125] degC.
// [assumed] A reply line is at most kMaxLine characters (the longest XDR line is ~60).
// [assumed] Angles in degrees and the temperature are printed "%07.3f" (sign or leading zero, two
//   digits, three decimals), as in every published example; a field of another shape is a format
//   error. Microradian values are taken as any decimal.
//
// Integrity: the SIM format carries no checksum, so a flipped digit cannot be detected; the
// driver selects XDR at start-up by default for that reason.
#include <cstddef>
#include <cstdint>

namespace dss::tufftilt::wire {

inline constexpr std::uint32_t kBaud = 9600;
inline constexpr char kCommandStart = '*';
inline constexpr const char* kDefaultTarget = "99";
inline constexpr const char* kDefaultSource = "00";
inline constexpr const char* kEol = "\r\n";

inline constexpr const char* kCmdRead = "XY";
inline constexpr const char* kCmdPolledMode = "XYC-OFF";
inline constexpr const char* kCmdFormatSim = "SO-SIM";
inline constexpr const char* kCmdFormatXdr = "SO-XDR";
inline constexpr const char* kCmdEchoOff = "ECHO-OFF";  // [assumed]

inline constexpr char kReplyStart = '$';
inline constexpr const char* kXdrTalker = "$YXXDR,";
inline constexpr const char* kErrorPrefix = "ERR";

inline constexpr std::size_t kMaxLine = 96;
inline constexpr std::size_t kMaxCommand = 32;
inline constexpr std::size_t kMaxSerial = 15;

inline constexpr std::size_t kFixedFieldChars = 7;     // "-00.920", "030.045"
inline constexpr std::size_t kFixedFieldDecimals = 3;

inline constexpr double kRangeDeg = 50.0;
inline constexpr double kMinTempC = -55.0, kMaxTempC = 125.0;
inline constexpr double kDegPerMicroradian = 180.0 / 3.14159265358979323846 * 1e-6;

}  // namespace dss::tufftilt::wire
