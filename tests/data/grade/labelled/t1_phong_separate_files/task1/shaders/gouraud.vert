varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

vec3 PhongReflection( vec3 C, vec3 L, vec3 N, vec3 V )
{
    vec3 R = reflect( -L, N );
    float dd = max( dot( N, L ), 0.0 );
    float ds = 0.0;
    if ( dd > 0.0 )
    {
        ds = pow( max( dot( R, V ), 0.0 ), 50.0 );
    }
    return C * ( 0.3 + 0.5 * dd + 0.8 * ds );
}

void main()
{
    point_position = modelViewMatrix * vec4( position, 1.0 );
    normal_vector = normalMatrix * normal;
    vec3 L = normalize( light_position - point_position.xyz );
    vec3 N = normalize( normal_vector );
    vec3 V = normalize( -point_position.xyz );
    point_color = PhongReflection( color, L, N, V );
    gl_Position = projectionMatrix * point_position;
}
