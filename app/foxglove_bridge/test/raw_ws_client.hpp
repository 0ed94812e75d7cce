#pragma once
// A WebSocket client on a plain POSIX socket, for testing hitch foxglove's server byte by byte:
// the handshake with or without the subprotocol, masked text and binary frames of any size,
// and the server's frames read back as they arrive. It reads only when asked, so a test can
// leave it unread (a stalled client); `receive_buffer` shrinks the kernel's buffer first so
// the server's own queue, not the kernel, holds what it does not read.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace hitch::foxglove_bridge::test {

struct WsFrame {
  std::uint8_t opcode = 0;  // 0x1 text, 0x2 binary, 0x8 close
  std::string payload;
  std::uint16_t close_code() const {
    return payload.size() >= 2 ? static_cast<std::uint16_t>((static_cast<unsigned char>(payload[0]) << 8) |
                                                             static_cast<unsigned char>(payload[1]))
                               : 0;
  }
};

class RawWsClient {
 public:
  RawWsClient() = default;
  ~RawWsClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawWsClient(const RawWsClient&) = delete;
  RawWsClient& operator=(const RawWsClient&) = delete;

  bool connect(unsigned short port, int receive_buffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return false;
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  }

  // Sends an HTTP request as written and returns the status code of the answer (0: none).
  int http(const std::string& request_head) {
    if (!write_all(request_head)) return 0;
    const auto head = read_head();
    if (!head || head->rfind("HTTP/1.1 ", 0) != 0) return 0;
    return std::stoi(head->substr(9, 3));
  }

  // The WebSocket upgrade; the status code of the answer (101: open).
  int handshake(unsigned short port, const char* subprotocol = "foxglove.websocket.v1") {
    std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
    if (subprotocol != nullptr) request += std::string("Sec-WebSocket-Protocol: ") + subprotocol + "\r\n";
    request += "\r\n";
    return http(request);
  }

  bool send_text(const std::string& text) { return send_frame(0x1, text); }
  bool send_binary(const std::string& bytes) { return send_frame(0x2, bytes); }

  // The next frame, or nullopt when none came within the timeout or the connection ended.
  std::optional<WsFrame> read(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    auto need = [&](std::size_t n) { return fill(n, deadline); };
    if (!need(2)) return std::nullopt;
    WsFrame frame;
    frame.opcode = static_cast<std::uint8_t>(buffer_[0]) & 0x0FU;
    std::uint64_t length = static_cast<std::uint8_t>(buffer_[1]) & 0x7FU;
    std::size_t header = 2;
    if (length == 126) {
      if (!need(4)) return std::nullopt;
      length = (static_cast<std::uint64_t>(static_cast<unsigned char>(buffer_[2])) << 8) |
               static_cast<unsigned char>(buffer_[3]);
      header = 4;
    } else if (length == 127) {
      if (!need(10)) return std::nullopt;
      length = 0;
      for (int i = 0; i < 8; ++i) length = (length << 8) | static_cast<unsigned char>(buffer_[2 + static_cast<std::size_t>(i)]);
      header = 10;
    }
    if (!need(header + length)) return std::nullopt;
    frame.payload = buffer_.substr(header, length);
    buffer_.erase(0, header + length);
    return frame;
  }

  // The next frame of the given opcode, skipping others.
  std::optional<WsFrame> read_op(std::uint8_t opcode, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      auto frame = read(left);
      if (!frame) return std::nullopt;
      if (frame->opcode == opcode || frame->opcode == 0x8) return frame;
    }
  }

 private:
  bool write_all(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool send_frame(std::uint8_t opcode, const std::string& payload) {
    std::string frame;
    frame.push_back(static_cast<char>(0x80U | opcode));
    const std::uint64_t n = payload.size();
    if (n < 126) {
      frame.push_back(static_cast<char>(0x80U | n));
    } else if (n <= 0xFFFF) {
      frame.push_back(static_cast<char>(0x80U | 126U));
      frame.push_back(static_cast<char>((n >> 8) & 0xFFU));
      frame.push_back(static_cast<char>(n & 0xFFU));
    } else {
      frame.push_back(static_cast<char>(0x80U | 127U));
      for (int i = 7; i >= 0; --i) frame.push_back(static_cast<char>((n >> (8 * i)) & 0xFFU));
    }
    const unsigned char mask[4] = {0x37, 0xfa, 0x21, 0x3d};
    frame.append(reinterpret_cast<const char*>(mask), 4);
    for (std::size_t i = 0; i < payload.size(); ++i) frame.push_back(static_cast<char>(payload[i] ^ static_cast<char>(mask[i % 4])));
    return write_all(frame);
  }
  bool fill(std::size_t n, std::chrono::steady_clock::time_point deadline) {
    while (buffer_.size() < n) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      char chunk[65536];
      const ssize_t got = ::recv(fd_, chunk, sizeof chunk, 0);
      if (got <= 0) return false;
      buffer_.append(chunk, static_cast<std::size_t>(got));
    }
    return true;
  }
  std::optional<std::string> read_head() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    for (;;) {
      const std::size_t end = buffer_.find("\r\n\r\n");
      if (end != std::string::npos) {
        std::string head = buffer_.substr(0, end);
        buffer_.erase(0, end + 4);
        return head;
      }
      if (!fill(buffer_.size() + 1, deadline)) return std::nullopt;
    }
  }
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace hitch::foxglove_bridge::test
