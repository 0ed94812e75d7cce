#include "contracts/dbc/can_database.hpp"

namespace hitch::can_bus {

int MessageDef::signal_index(std::string_view signal_name) const noexcept {
  for (std::size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == signal_name) return static_cast<int>(i);
  }
  return -1;
}

const MessageDef* CanDatabase::find(std::uint32_t id) const noexcept {
  const int index = message_index(id);
  return index < 0 ? nullptr : &messages[static_cast<std::size_t>(index)];
}

const MessageDef* CanDatabase::find(std::string_view message_name) const noexcept {
  for (const MessageDef& message : messages) {
    if (message.name == message_name) return &message;
  }
  return nullptr;
}

bool CanDatabase::has_node(std::string_view node) const noexcept {
  for (const std::string& known : nodes) {
    if (known == node) return true;
  }
  return false;
}

void CanDatabase::rebuild_index() noexcept {
  index_by_id_.fill(-1);
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i].id < index_by_id_.size()) index_by_id_[messages[i].id] = static_cast<std::int16_t>(i);
  }
}

}  // namespace hitch::can_bus
