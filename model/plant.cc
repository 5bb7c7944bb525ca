#include "model/plant.h"

namespace bagflow::model {

void CountMovedCarts(double dt_s, const std::function<double(int)>& entry_m,
                     const std::function<bool(int)>& loaded, PlantStep* step) {
  for (int i = 0; i < step->realised_inputs.size(); ++i) {
    const double carts = step->realised_inputs[i] * dt_s;
    if (carts <= 0.0) continue;
    step->moved_carts += carts;
    (loaded(i) ? step->cart_m_loaded : step->cart_m_empty) += carts * entry_m(i);
  }
}

}  // namespace bagflow::model
