// A crowd header the violations include.
#pragma once
