#include "caligo/host/link_factory.hpp"

#include <charconv>

#include "caligo/host/ether_dream_link.hpp"
#include "caligo/host/helios_link.hpp"
#include "caligo/host/projector_link.hpp"
#include "caligo/protocol/ether_dream.hpp"
#include "caligo/protocol/helios.hpp"
#include "caligo/protocol/usb_transport.hpp"

namespace caligo::host {
namespace {

constexpr std::string_view kTcp = "tcp://", kUsb = "usb://", kEtherDream = "etherdream://",
                           kHelios = "helios://";

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// A connecting end's HOST:PORT: the port 1..65535.
HostPort connect_address(std::string_view text) {
  HostPort hp;
  try {
    hp = parse_host_port(text);
  } catch (const std::invalid_argument& e) {
    throw LinkError(e.what());
  }
  if (hp.port == 0) throw LinkError("port must lie in 1..65535");
  return hp;
}

std::unique_ptr<protocol::Transport> connect_tcp(const HostPort& hp) {
  try {
    return protocol::StreamTransport::connect_tcp(hp.host, hp.port);
  } catch (const protocol::TransportError& e) {
    throw LinkError(e.what());
  }
}

}  // namespace

HostPort parse_host_port(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw std::invalid_argument("give HOST:PORT, e.g. 127.0.0.1:7700");
  }
  const std::string_view digits = text.substr(colon + 1);
  int port = -1;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty() || port < 0 ||
      port > 65535) {
    throw std::invalid_argument("port must lie in 0..65535");
  }
  return {std::string(text.substr(0, colon)), port};
}

std::unique_ptr<protocol::Transport> open_projector_transport(const std::string& url) {
  const std::string_view u = url;
  try {
    if (starts_with(u, kUsb)) {
      protocol::UsbDeviceId id;
      try {
        id = protocol::parse_usb_id(url.substr(kUsb.size()));
      } catch (const std::invalid_argument& e) {
        throw LinkError(e.what());
      }
      return protocol::UsbTransport::open(id);
    }
    if (!starts_with(u, kTcp)) {
      throw LinkError(
          "give tcp://HOST:PORT, usb://VVVV:PPPP, etherdream://HOST[:PORT] or helios://[NAME] "
          "(not '" +
          url + "')");
    }
    return connect_tcp(connect_address(u.substr(kTcp.size())));
  } catch (const protocol::TransportError& e) {
    throw LinkError(e.what());
  }
}

std::unique_ptr<FieldLink> open_field_link(const std::string& url, const DisplaySetup& display) {
  const std::string_view u = url;
  if (starts_with(u, kEtherDream)) {
    const calligraphic::CalligraphicProjector& projector = display.require_projector();
    std::string where(u.substr(kEtherDream.size()));
    if (where.find(':') == std::string::npos) {
      where += ":" + std::to_string(protocol::ether_dream::kTcpPort);
    }
    return std::make_unique<EtherDreamLink>(connect_tcp(connect_address(where)),
                                            display.dac_or_default(), projector);
  }
  if (starts_with(u, kHelios)) {
    const calligraphic::CalligraphicProjector& projector = display.require_projector();
    std::unique_ptr<protocol::HeliosUsb> dac;
    try {
      dac = protocol::HeliosUsb::open(url.substr(kHelios.size()));
    } catch (const protocol::TransportError& e) {
      throw LinkError(e.what());
    } catch (const protocol::helios::ParseError& e) {
      throw LinkError(std::string("the Helios answered: ") + e.what());
    }
    return std::make_unique<HeliosLink>(std::move(dac), display.dac_or_default(), projector);
  }
  return std::make_unique<ProjectorLink>(open_projector_transport(url));
}

std::vector<std::unique_ptr<FieldLink>> open_field_links(const std::vector<std::string>& urls,
                                                         std::size_t channels,
                                                         const DisplaySetup& display) {
  if (urls.size() > channels) {
    throw LinkError(std::to_string(urls.size()) + " projectors for " + std::to_string(channels) +
                    " channels");
  }
  std::vector<std::unique_ptr<FieldLink>> links(channels);
  for (std::size_t k = 0; k < urls.size(); ++k) links[k] = open_field_link(urls[k], display);
  return links;
}

}  // namespace caligo::host
