#include "contracts/dbc/dbc_parser.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace hitch::can_bus {

namespace {

struct ParseError {
  std::size_t line;
  std::string message;
};

class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}

  std::size_t line() const noexcept { return line_; }
  bool done() const noexcept { return at_ >= text_.size(); }
  char peek() const noexcept { return done() ? '\0' : text_[at_]; }

  void skip_space() noexcept {
    while (!done() && (peek() == ' ' || peek() == '\t' || peek() == '\r' || peek() == '\n')) advance();
  }
  void skip_line_space() noexcept {
    while (!done() && (peek() == ' ' || peek() == '\t' || peek() == '\r')) advance();
  }
  bool at_line_end() noexcept {
    skip_line_space();
    return done() || peek() == '\n';
  }
  void skip_rest_of_line() noexcept {
    while (!done() && peek() != '\n') advance();
  }
  // True when the next line starts with a space or a tab and has something on it.
  bool next_line_is_indented() const noexcept {
    std::size_t at = at_;
    while (at < text_.size() && text_[at] != '\n') ++at;
    if (at >= text_.size()) return false;
    ++at;
    if (at >= text_.size() || (text_[at] != ' ' && text_[at] != '\t')) return false;
    while (at < text_.size() && (text_[at] == ' ' || text_[at] == '\t' || text_[at] == '\r')) ++at;
    return at < text_.size() && text_[at] != '\n';
  }
  void advance() noexcept {
    if (text_[at_] == '\n') ++line_;
    ++at_;
  }

  static bool is_word_char(char c) noexcept {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  }

  std::string_view word() {
    skip_space();
    const std::size_t start = at_;
    while (!done() && is_word_char(peek())) advance();
    if (start == at_) throw ParseError{line_, std::string("expected a name, found ") + describe()};
    return text_.substr(start, at_ - start);
  }
  std::string_view word_on_line() {
    skip_line_space();
    if (at_line_end()) throw ParseError{line_, "unexpected end of line"};
    return word();
  }
  void expect(char c) {
    skip_space();
    if (peek() != c || done()) throw ParseError{line_, std::string("expected '") + c + "', found " + describe()};
    advance();
  }
  bool take(char c) {
    skip_space();
    if (done() || peek() != c) return false;
    advance();
    return true;
  }
  std::string string_literal() {
    skip_space();
    if (peek() != '"' || done()) throw ParseError{line_, "expected a quoted string, found " + describe()};
    const std::size_t start_line = line_;
    advance();
    std::string value;
    while (!done() && peek() != '"') {
      if (peek() == '\\' && at_ + 1 < text_.size()) advance();
      value.push_back(peek());
      advance();
    }
    if (done()) throw ParseError{start_line, "string is not closed"};
    advance();
    return value;
  }
  double number() {
    skip_space();
    const std::size_t start = at_;
    while (!done() && (is_word_char(peek()) || peek() == '.' || peek() == '-' || peek() == '+')) advance();
    const std::string_view token = text_.substr(start, at_ - start);
    double value = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size() || !std::isfinite(value)) {
      throw ParseError{line_, "expected a number, found '" + std::string(token) + "'"};
    }
    return value;
  }
  std::uint64_t unsigned_number() {
    skip_space();
    const std::size_t start = at_;
    while (!done() && peek() >= '0' && peek() <= '9') advance();
    const std::string_view token = text_.substr(start, at_ - start);
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size()) {
      throw ParseError{line_, "expected an unsigned integer, found " + describe()};
    }
    return value;
  }
  // Skips to the ';' that ends a statement, stepping over strings.
  void skip_statement() {
    const std::size_t start_line = line_;
    while (!done()) {
      if (peek() == '"') {
        string_literal();
        continue;
      }
      if (peek() == ';') {
        advance();
        return;
      }
      advance();
    }
    throw ParseError{start_line, "statement is not closed by ';'"};
  }

 private:
  std::string describe() const {
    if (done()) return "end of file";
    if (peek() == '\n') return "end of line";
    return std::string("'") + peek() + "'";
  }

  std::string_view text_;
  std::size_t at_ = 0;
  std::size_t line_ = 1;
};

class DbcParser {
 public:
  DbcParser(std::string_view text, CanDatabase& out) : in_(text), db_(out) {}

  void parse() {
    db_ = CanDatabase{};
    for (;;) {
      in_.skip_space();
      if (in_.done()) break;
      statement_line_ = in_.line();
      const std::string_view keyword = in_.word();
      if (keyword == "VERSION") {
        db_.version = in_.string_literal();
      } else if (keyword == "NS_") {
        in_.expect(':');
        // The NS_ block lists the optional keywords, one indented line each.
        while (in_.next_line_is_indented()) {
          in_.skip_rest_of_line();
          in_.advance();
        }
        in_.skip_rest_of_line();
      } else if (keyword == "BS_") {
        in_.expect(':');
        in_.skip_rest_of_line();
      } else if (keyword == "BU_") {
        parse_nodes();
      } else if (keyword == "BO_") {
        parse_message();
      } else if (keyword == "SG_") {
        parse_signal();
      } else if (keyword == "CM_") {
        parse_comment();
      } else if (keyword == "BA_") {
        parse_attribute();
      } else if (keyword == "SIG_VALTYPE_") {
        fail("float signals (SIG_VALTYPE_) are not supported");
      } else if (keyword == "SG_MUL_VAL_") {
        fail("multiplexed signals (SG_MUL_VAL_) are not supported");
      } else if (keyword == "BA_DEF_" || keyword == "BA_DEF_DEF_" || keyword == "VAL_" || keyword == "VAL_TABLE_" ||
                 keyword == "BO_TX_BU_" || keyword == "SIG_GROUP_" || keyword == "BA_DEF_REL_" ||
                 keyword == "BA_DEF_DEF_REL_" || keyword == "BA_REL_" || keyword == "EV_") {
        in_.skip_statement();
      } else {
        fail("unknown keyword '" + std::string(keyword) + "'");
      }
    }
    db_.rebuild_index();
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw ParseError{statement_line_, message}; }

  void parse_nodes() {
    in_.expect(':');
    while (!in_.at_line_end()) {
      const std::string node(in_.word());
      if (db_.has_node(node)) fail("node '" + node + "' is declared twice");
      db_.nodes.push_back(node);
    }
  }

  bool known_node(std::string_view node) const { return node == "Vector__XXX" || db_.has_node(node); }

  void parse_message() {
    MessageDef message;
    const std::uint64_t id = in_.unsigned_number();
    if (id > 0x7FF) fail("message id " + std::to_string(id) + " is not an 11-bit id (hitch uses standard ids only)");
    message.id = static_cast<std::uint32_t>(id);
    message.name = std::string(in_.word());
    in_.expect(':');
    const std::uint64_t dlc = in_.unsigned_number();
    if (dlc > 8) fail("message " + message.name + ": DLC " + std::to_string(dlc) + " is more than 8");
    message.dlc = static_cast<std::uint8_t>(dlc);
    message.sender = std::string(in_.word_on_line());
    if (!known_node(message.sender)) fail("message " + message.name + ": sender '" + message.sender + "' is not in BU_");
    if (!in_.at_line_end()) fail("message " + message.name + ": unexpected text after the sender");
    if (find_message_slow(message.id) != nullptr) {
      fail("message id " + std::to_string(id) + " is defined twice");
    }
    if (db_.find(message.name) != nullptr) fail("message name " + message.name + " is defined twice");
    db_.messages.push_back(std::move(message));
  }

  const MessageDef* find_message_slow(std::uint32_t id) const {
    for (const MessageDef& message : db_.messages) {
      if (message.id == id) return &message;
    }
    return nullptr;
  }

  void parse_signal() {
    if (db_.messages.empty()) fail("SG_ before any BO_");
    MessageDef& message = db_.messages.back();
    SignalDef signal;
    signal.name = std::string(in_.word());
    in_.skip_space();
    if (in_.peek() != ':') fail("signal " + signal.name + ": multiplexed signals are not supported");
    in_.expect(':');
    const std::uint64_t start = in_.unsigned_number();
    in_.expect('|');
    const std::uint64_t length = in_.unsigned_number();
    in_.expect('@');
    const std::uint64_t order = in_.unsigned_number();
    if (order > 1) fail("signal " + signal.name + ": byte order must be @0 (Motorola) or @1 (Intel)");
    in_.skip_space();
    if (in_.peek() != '+' && in_.peek() != '-') fail("signal " + signal.name + ": expected '+' or '-' after the byte order");
    signal.is_signed = in_.peek() == '-';
    in_.advance();
    in_.expect('(');
    signal.scale = in_.number();
    in_.expect(',');
    signal.offset = in_.number();
    in_.expect(')');
    in_.expect('[');
    signal.minimum = in_.number();
    in_.expect('|');
    signal.maximum = in_.number();
    in_.expect(']');
    signal.unit = in_.string_literal();
    while (!in_.at_line_end()) {
      const std::string receiver(in_.word());
      if (!known_node(receiver)) fail("signal " + signal.name + ": receiver '" + receiver + "' is not in BU_");
      signal.receivers.push_back(receiver);
      in_.skip_line_space();
      if (in_.peek() == ',') in_.advance();
    }
    if (length < 1 || length > 64) fail("signal " + signal.name + ": length must be 1 to 64 bits");
    if (signal.scale == 0.0) fail("signal " + signal.name + ": scale must not be 0");
    if (signal.minimum > signal.maximum) fail("signal " + signal.name + ": minimum is above maximum");
    signal.start_bit = static_cast<std::uint16_t>(start > 511 ? 511 : start);
    signal.length = static_cast<std::uint8_t>(length);
    signal.byte_order = order == 1 ? ByteOrder::kIntel : ByteOrder::kMotorola;
    lay_out(message, signal, start);
    check_role(signal);
    if (message.signal_index(signal.name) >= 0) fail("signal " + signal.name + " is defined twice in " + message.name);
    if (signal.name == kCounterSignalName) message.counter_index = static_cast<int>(message.signals.size());
    if (signal.name == kChecksumSignalName) message.checksum_index = static_cast<int>(message.signals.size());
    message.signals.push_back(std::move(signal));
  }

  // Where the signal's bits sit in the 64-bit word, and whether they fit and stay clear of
  // the message's other signals.
  void lay_out(const MessageDef& message, SignalDef& signal, std::uint64_t start) {
    const std::uint64_t payload_bits = 8u * message.dlc;
    std::uint64_t occupied = 0;  // bit i: little-endian word bit i (Intel numbering)
    const auto mark = [&](std::uint64_t dbc_bit) { occupied |= std::uint64_t{1} << dbc_bit; };
    if (signal.byte_order == ByteOrder::kIntel) {
      // start > payload_bits - length, not start + length > payload_bits: a start bit near
      // 2^64 would wrap the sum back into the payload.
      if (start >= payload_bits || signal.length > payload_bits - start) fail("signal " + signal.name + " does not fit in the " + std::to_string(message.dlc) + "-byte payload");
      signal.shift = static_cast<std::uint8_t>(start);
      for (std::uint64_t b = start; b < start + signal.length; ++b) mark(b);
    } else {
      // Motorola: the start bit is the MSB in DBC numbering (byte * 8 + bit, bit 0 = LSB);
      // in big-endian bit order (0 = MSB of byte 0) it is k = byte * 8 + 7 - bit, and the
      // signal runs from k to k + length - 1.
      if (start >= payload_bits) fail("signal " + signal.name + " does not fit in the " + std::to_string(message.dlc) + "-byte payload");
      const std::uint64_t msb = (start / 8) * 8 + (7 - start % 8);
      const std::uint64_t lsb = msb + signal.length - 1;
      if (lsb >= payload_bits) fail("signal " + signal.name + " does not fit in the " + std::to_string(message.dlc) + "-byte payload");
      signal.shift = static_cast<std::uint8_t>(63 - lsb);
      for (std::uint64_t k = msb; k <= lsb; ++k) mark((k / 8) * 8 + (7 - k % 8));
    }
    signal.mask = signal.length == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << signal.length) - 1;
    for (const SignalDef& other : message.signals) {
      if ((occupied & bits_of(other)) != 0) fail("signal " + signal.name + " overlaps signal " + other.name);
    }
  }

  static std::uint64_t bits_of(const SignalDef& signal) {
    std::uint64_t bits = 0;
    for (unsigned i = 0; i < signal.length; ++i) {
      if (signal.byte_order == ByteOrder::kIntel) {
        bits |= std::uint64_t{1} << (signal.start_bit + i);
      } else {
        const unsigned k = 63u - signal.shift - i;  // big-endian position of bit i from the LSB
        bits |= std::uint64_t{1} << ((k / 8) * 8 + (7 - k % 8));
      }
    }
    return bits;
  }

  void check_role(const SignalDef& signal) {
    const bool plain = !signal.is_signed && signal.scale == 1.0 && signal.offset == 0.0;
    if (signal.name == kChecksumSignalName &&
        !(plain && signal.length == 8 && signal.byte_order == ByteOrder::kIntel && signal.start_bit % 8 == 0)) {
      fail("signal Checksum must be an unsigned, byte-aligned 8-bit Intel signal with scale 1 and offset 0");
    }
    if (signal.name == kCounterSignalName && !(plain && signal.length == 4)) {
      fail("signal AliveCounter must be an unsigned 4-bit signal with scale 1 and offset 0");
    }
  }

  MessageDef& message_by_id(std::uint64_t id) {
    for (MessageDef& message : db_.messages) {
      if (message.id == id) return message;
    }
    fail("message id " + std::to_string(id) + " is not defined");
  }

  void parse_comment() {
    in_.skip_space();
    if (in_.peek() == '"') {
      in_.string_literal();
    } else {
      const std::string_view object = in_.word();
      if (object == "BU_") {
        const std::string node(in_.word());
        if (!db_.has_node(node)) fail("comment for undeclared node '" + node + "'");
        in_.string_literal();
      } else if (object == "BO_") {
        MessageDef& message = message_by_id(in_.unsigned_number());
        message.comment = in_.string_literal();
      } else if (object == "SG_") {
        MessageDef& message = message_by_id(in_.unsigned_number());
        const std::string name(in_.word());
        const int index = message.signal_index(name);
        if (index < 0) fail("comment for unknown signal " + message.name + "." + name);
        message.signals[static_cast<std::size_t>(index)].comment = in_.string_literal();
      } else if (object == "EV_") {
        in_.word();
        in_.string_literal();
      } else {
        fail("CM_ for an unknown object type '" + std::string(object) + "'");
      }
    }
    in_.expect(';');
  }

  void parse_attribute() {
    const std::string name = in_.string_literal();
    in_.skip_space();
    if (in_.peek() != 'B' || (name != "GenMsgCycleTime" && name != "HitchTimeoutMs")) {
      in_.skip_statement();
      return;
    }
    const std::string_view object = in_.word();
    if (object != "BO_") fail("attribute " + name + " applies to messages (BO_), not " + std::string(object));
    MessageDef& message = message_by_id(in_.unsigned_number());
    const double value = in_.number();
    if (value < 0.0 || value > 600000.0 || value != std::floor(value)) fail("attribute " + name + ": expected whole milliseconds");
    (name == "GenMsgCycleTime" ? message.cycle_time_ms : message.timeout_ms) = static_cast<std::uint32_t>(value);
    in_.expect(';');
  }

  Cursor in_;
  CanDatabase& db_;
  std::size_t statement_line_ = 1;
};

}  // namespace

DbcParseResult parse_dbc(std::string_view text, CanDatabase& out) {
  DbcParseResult result;
  try {
    DbcParser(text, out).parse();
    result.ok = true;
  } catch (const ParseError& error) {
    result.line = error.line;
    result.message = error.message;
    out = CanDatabase{};
  }
  return result;
}

bool load_dbc_file(const std::string& path, CanDatabase& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  const DbcParseResult result = parse_dbc(text.str(), out);
  if (!result.ok) error = path + ":" + std::to_string(result.line) + ": " + result.message;
  return result.ok;
}

}  // namespace hitch::can_bus
