#pragma once
// Static storage for one object constructed later (placement new; no heap). The images build
// their node in main(), after the board is up and, for the monitor, after the spec is parsed.
#include <cstddef>
#include <new>
#include <utility>

namespace fleet::image {

template <class T>
class StaticInstance {
public:
    /// Constructs the object; a second call returns the first object unchanged.
    template <class... Args>
    T& emplace(Args&&... args) {
        if (object_ == nullptr) object_ = new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
        return *object_;
    }
    T* get() { return object_; }

private:
    alignas(T) unsigned char storage_[sizeof(T)];
    T* object_ = nullptr;
};

}  // namespace fleet::image
