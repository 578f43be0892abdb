#include "images/image_status.hpp"

extern "C" {
fleet::image::ImageStatus fleet_image_status;
}
