"""Skills"""
