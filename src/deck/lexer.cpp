#include "deck/record.hpp"
