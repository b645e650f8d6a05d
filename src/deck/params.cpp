#include "deck/params.hpp"
