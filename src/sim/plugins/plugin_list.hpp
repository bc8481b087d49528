#pragma once
// A list of plug-in types, and the call of a templated function for the one a run names.

#include <string_view>
#include <utility>

namespace enmpc::sim {

template <class... Plugins>
struct PluginList {
  static constexpr int kSize = sizeof...(Plugins);

  // f.template operator()<P>() for each plug-in P, in order.
  template <class F>
  static constexpr void for_each(F&& f) {
    (f.template operator()<Plugins>(), ...);
  }

  // The result of f.template operator()<P>() for the plug-in whose kType is `type`, or of
  // none() if there is none.
  template <class F, class None>
  static constexpr auto with_type(std::string_view type, F&& f, None&& none) -> decltype(none()) {
    using Result = decltype(none());
    Result result{};
    bool found = false;
    (void)((type == Plugins::kType ? (result = f.template operator()<Plugins>(), found = true)
                                   : false) ||
           ...);
    if (!found) return none();
    return result;
  }
};

}  // namespace enmpc::sim
