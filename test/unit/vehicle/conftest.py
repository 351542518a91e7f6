"""Shared fixtures of the vehicle tests: both Table 2 coefficient sets."""
import pytest

from g500_onshore.params import load_vehicle

COEFFICIENT_FILES = ("coefficients_current.yaml", "coefficients_previous.yaml")


@pytest.fixture(params=COEFFICIENT_FILES, ids=("current", "previous"))
def vehicle_params(request):
    return load_vehicle(coefficients=request.param)


@pytest.fixture
def default_params():
    return load_vehicle()
