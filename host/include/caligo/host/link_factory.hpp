// The projector a URL names, opened as the FieldLink the frame loop drives (field_link.hpp):
//
//   tcp://HOST:PORT           caligo's protocol (protocol/SPEC.md) over TCP  -> ProjectorLink
//   usb://VVVV:PPPP           caligo's protocol over USB bulk (libusb)       -> ProjectorLink
//   etherdream://HOST[:PORT]  an Ether Dream laser DAC (port 7765 unless given) -> EtherDreamLink
//   helios://[NAME]           a Helios laser DAC on USB (the first, or the one of that name)
//                                                                            -> HeliosLink
//
// The DAC links draw with the display's [dac] model and its calligraphic projector
// (DisplaySetup). Every failure — a malformed URL, a port outside 1..65535, a projector that
// does not answer or answers wrongly — is a LinkError whose message says which.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "caligo/host/display_setup.hpp"
#include "caligo/host/field_link.hpp"
#include "caligo/protocol/transport.hpp"

namespace caligo::host {

// "HOST:PORT" split; the port 0..65535 (0: a listener's "any free port"). std::invalid_argument
// "give HOST:PORT, e.g. 127.0.0.1:7700" or "port must lie in 0..65535" otherwise.
struct HostPort {
  std::string host;
  int port = 0;
};
HostPort parse_host_port(std::string_view text);

// The transport of a tcp:// or usb:// URL, connected (caligo's protocol rides on it).
std::unique_ptr<protocol::Transport> open_projector_transport(const std::string& url);

// The link a URL names, opened (the table above). `display` gives a DAC link its [dac] model and
// calligraphic projector; DisplaySetupError when a DAC URL meets a display without a projector.
std::unique_ptr<FieldLink> open_field_link(const std::string& url, const DisplaySetup& display);

// One link per URL in channel order, in `channels` slots (null where a channel has none);
// LinkError "N projectors for M channels" when there are more URLs than channels.
std::vector<std::unique_ptr<FieldLink>> open_field_links(const std::vector<std::string>& urls,
                                                         std::size_t channels,
                                                         const DisplaySetup& display);

}  // namespace caligo::host
