#include "app/ObserverFactory.hpp"

#include "observe/CollisionObserver.hpp"
#include "observe/SettleObserver.hpp"
#include "observe/SpeedRatioObserver.hpp"

namespace hf {

std::vector<std::unique_ptr<Observer>> make_observers(const ObserveSpec& spec) {
  std::vector<std::unique_ptr<Observer>> out;
  if (spec.pair_collision)
    out.push_back(std::make_unique<PairCollisionObserver>(spec.pair_collision->first,
                                                          spec.pair_collision->second));
  if (spec.wall_collision)
    out.push_back(std::make_unique<WallCollisionObserver>(spec.wall_collision->first,
                                                          spec.wall_collision->second));
  if (spec.speed_ratio) out.push_back(std::make_unique<SpeedRatioObserver>(*spec.speed_ratio));
  if (spec.settle_box)
    out.push_back(
        std::make_unique<SettleObserver>(spec.settle_box->first, spec.settle_box->second));
  return out;
}

} // namespace hf
