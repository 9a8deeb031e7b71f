"""The method (Algorithm 1 and the learned ``best``): it names no simulator, object or skill."""
